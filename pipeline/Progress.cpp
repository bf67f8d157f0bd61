#include "pipeline/Progress.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

#include <fmt/format.h>

namespace rockslide {
namespace {
Progress::Mode pickMode() {
    const char* ci = std::getenv("CI");
    if (ci && std::strcmp(ci, "") != 0 && std::strcmp(ci, "0") != 0 && std::strcmp(ci, "false") != 0)
        return Progress::Mode::Quiet;
    return ::isatty(STDERR_FILENO) ? Progress::Mode::Terminal : Progress::Mode::Lines;
}
std::string duration(double s) {
    if (!(s >= 0) || s > 1e7) return "--";
    const int t = static_cast<int>(s + 0.5);
    if (t >= 3600) return fmt::format("{}h{:02d}m", t / 3600, (t / 60) % 60);
    if (t >= 60) return fmt::format("{}m{:02d}s", t / 60, t % 60);
    return fmt::format("{}s", t);
}
}  // namespace

Progress::Progress(std::string stage) : Progress(std::move(stage), pickMode()) {}
Progress::Progress(std::string stage, Mode mode) : m_stage(std::move(stage)), m_mode(mode) {}

void Progress::begin(const std::string& what, double total, const std::string& unit) {
    m_what = what;
    m_total = total > 0 ? total : 1.0;
    m_unit = unit;
    m_lastDecile = -1;
    m_start = m_lastPrint = std::chrono::steady_clock::now();
    if (m_mode != Mode::Terminal)
        std::fprintf(stderr, "[%s] %s: %g %s to do\n", m_stage.c_str(), m_what.c_str(), total, unit.c_str());
}

void Progress::update(double done, const std::string& extra) {
    const auto now = std::chrono::steady_clock::now();
    if (m_mode == Mode::Terminal) {
        if (now - m_lastPrint < std::chrono::milliseconds(200)) return;
        m_lastPrint = now;
        print(done, extra, false);
    } else if (m_mode == Mode::Lines) {
        const int decile = static_cast<int>(10.0 * done / m_total);
        if (decile <= m_lastDecile) return;
        m_lastDecile = decile;
        print(done, extra, false);
    }
}

void Progress::end(const std::string& extra) {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count();
    std::fprintf(stderr, "%s[%s] %s: done in %s%s%s\n", m_mode == Mode::Terminal ? "\r\033[K" : "",
                 m_stage.c_str(), m_what.c_str(), duration(s).c_str(), extra.empty() ? "" : ", ",
                 extra.c_str());
}

void Progress::print(double done, const std::string& extra, bool) {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count();
    const double rate = s > 0 ? done / s : 0;
    const double eta = rate > 0 ? (m_total - done) / rate : -1;
    const std::string line =
        fmt::format("[{}] {}: {:.4g}/{:.4g} {} ({:.0f} %), {:.3g} {}/s, ETA {}{}{}", m_stage, m_what, done,
                    m_total, m_unit, 100.0 * done / m_total, rate, m_unit, duration(eta),
                    extra.empty() ? "" : ", ", extra);
    if (m_mode == Mode::Terminal)
        std::fprintf(stderr, "\r\033[K%s", line.c_str());
    else
        std::fprintf(stderr, "%s\n", line.c_str());
    std::fflush(stderr);
}

}  // namespace rockslide
