#include "render/OffscreenContext.hpp"

// GL/osmesa.h first: glew.h (pulled in by VTK's OpenGL headers) undefines GLAPI.
#include <GL/osmesa.h>

#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>

#include <cstring>
#include <vector>

#include "pipeline/Errors.hpp"

namespace rockslide {

struct OffscreenContext::Impl {
    int width = 0, height = 0;
    OSMesaContext context = nullptr;
    std::vector<unsigned char> buffer;
    vtkSmartPointer<vtkGenericOpenGLRenderWindow> window;
    std::string version, renderer;
};

OffscreenContext::OffscreenContext(int width, int height) : m_impl(std::make_unique<Impl>()) {
    if (width < 16 || height < 16 || width > 8192 || height > 8192)
        throw Error("off-screen render: image size " + std::to_string(width) + "x" +
                    std::to_string(height) + " is outside 16..8192 pixels");
    m_impl->width = width;
    m_impl->height = height;
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           24,
                           OSMESA_STENCIL_BITS,
                           8,
                           OSMESA_ACCUM_BITS,
                           0,
                           OSMESA_PROFILE,
                           OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION,
                           3,
                           OSMESA_CONTEXT_MINOR_VERSION,
                           2,
                           0};
    m_impl->context = OSMesaCreateContextAttribs(attribs, nullptr);
    if (!m_impl->context)
        throw Error(
            "off-screen render: OSMesaCreateContextAttribs failed (is libosmesa6 installed "
            "and does Mesa offer a 3.2 core profile?)");
    m_impl->buffer.assign(static_cast<std::size_t>(width) * height * 4, 0);
    if (!OSMesaMakeCurrent(m_impl->context, m_impl->buffer.data(), GL_UNSIGNED_BYTE, width,
                           height)) {
        OSMesaDestroyContext(m_impl->context);
        throw Error("off-screen render: OSMesaMakeCurrent failed");
    }
    const auto* v = glGetString(GL_VERSION);
    if (!v) {
        OSMesaDestroyContext(m_impl->context);
        throw Error(
            "off-screen render: glGetString(GL_VERSION) is null: GL calls do not reach "
            "OSMesa (link OSMesa before any libGL/libOpenGL, and compile "
            "render/OsMesaShim.cpp into the executable with ENABLE_EXPORTS)");
    }
    m_impl->version = reinterpret_cast<const char*>(v);
    if (const auto* r = glGetString(GL_RENDERER))
        m_impl->renderer = reinterpret_cast<const char*>(r);

    auto& win = m_impl->window;
    win = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
    win->SetSize(width, height);
    win->SetOwnContext(false);
    win->SetIsCurrent(true);
    win->SetReadyForRendering(true);
    win->SetSupportsOpenGL(1);
    win->SetIsDirect(1);
    win->SetMultiSamples(0);
    win->SetAlphaBitPlanes(0);
    win->InitializeFromCurrentContext();
}

OffscreenContext::~OffscreenContext() {
    if (m_impl->window) {
        m_impl->window->Finalize();
        m_impl->window = nullptr;
    }
    if (m_impl->context) OSMesaDestroyContext(m_impl->context);
}

int OffscreenContext::width() const {
    return m_impl->width;
}
int OffscreenContext::height() const {
    return m_impl->height;
}
std::string OffscreenContext::glVersion() const {
    return m_impl->version;
}
std::string OffscreenContext::glRenderer() const {
    return m_impl->renderer;
}
void* OffscreenContext::vtkWindow() {
    return m_impl->window.Get();
}

RgbImage OffscreenContext::capture() {
    auto* win = m_impl->window.Get();
    win->Render();
    vtkNew<vtkWindowToImageFilter> grab;
    grab->SetInput(win);
    grab->SetInputBufferTypeToRGB();
    grab->ReadFrontBufferOff();
    grab->ShouldRerenderOff();
    grab->Update();
    vtkImageData* img = grab->GetOutput();
    int dims[3];
    img->GetDimensions(dims);
    auto* scalars = vtkUnsignedCharArray::SafeDownCast(img->GetPointData()->GetScalars());
    if (!scalars || dims[0] != m_impl->width || dims[1] != m_impl->height ||
        scalars->GetNumberOfComponents() != 3)
        throw Error("off-screen render: the read-back image has an unexpected size or format");
    RgbImage out(dims[0], dims[1]);
    const unsigned char* src = scalars->GetPointer(0);
    // VTK images start at the bottom row; RgbImage at the top.
    for (int y = 0; y < dims[1]; ++y)
        std::memcpy(out.pixel(0, dims[1] - 1 - y), src + static_cast<std::size_t>(y) * dims[0] * 3,
                    static_cast<std::size_t>(dims[0]) * 3);
    return out;
}

}  // namespace rockslide
