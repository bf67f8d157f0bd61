#include "terrain/GdalSupport.hpp"

#include <cpl_error.h>
#include <gdal.h>

#include <mutex>

namespace rockslide::gdal {
namespace {
void CPL_STDCALL quietHandler(CPLErr, CPLErrorNum, const char*) {}
}  // namespace

void ensureInitialised() {
    static std::once_flag once;
    std::call_once(once, [] {
        GDALAllRegister();
        CPLSetErrorHandler(quietHandler);
    });
}

std::string takeLastError() {
    std::string msg = CPLGetLastErrorMsg() ? CPLGetLastErrorMsg() : "";
    CPLErrorReset();
    return msg;
}

}  // namespace rockslide::gdal
