#pragma once
// Progress of long work: on a terminal a live line (stage, done/total, rate, ETA); otherwise
// plain log lines at 10 % steps; under CI (CI=true) only the start and end lines.
#include <chrono>
#include <string>

namespace rockslide {

class Progress {
public:
    enum class Mode { Terminal, Lines, Quiet };
    explicit Progress(std::string stage);  // picks the mode from isatty(stderr) and $CI
    Progress(std::string stage, Mode mode);

    // `unit` names what is counted ("s simulated", "triangles"); total > 0.
    void begin(const std::string& what, double total, const std::string& unit);
    void update(double done, const std::string& extra = "");
    void end(const std::string& extra = "");
    Mode mode() const { return m_mode; }

private:
    void print(double done, const std::string& extra, bool final);
    std::string m_stage, m_what, m_unit;
    Mode m_mode;
    double m_total = 1.0;
    int m_lastDecile = -1;
    std::chrono::steady_clock::time_point m_start, m_lastPrint;
};

}  // namespace rockslide
