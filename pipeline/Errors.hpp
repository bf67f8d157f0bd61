#pragma once
// The project's error types. Each carries what a user needs to fix the problem: the file,
// the key path, the step and particle. The CLI catches them once and prints what().
#include <cstdint>
#include <stdexcept>
#include <string>

namespace rockslide {

class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// A config problem: `file: key.path: message (fix)`.
class ConfigError : public Error {
public:
    ConfigError(std::string file, std::string keyPath, const std::string& message,
                const std::string& fix = "");
    const std::string& file() const { return m_file; }
    const std::string& keyPath() const { return m_keyPath; }

private:
    std::string m_file;
    std::string m_keyPath;
};

// A file that cannot be read or written: `file: message (fix)`.
class IoError : public Error {
public:
    IoError(std::string file, const std::string& message, const std::string& fix = "");
    const std::string& file() const { return m_file; }

private:
    std::string m_file;
};

// A simulation that went wrong: `step N, t = T s, particle P: message`.
class SimulationError : public Error {
public:
    SimulationError(std::int64_t step, double time, std::int64_t particle, const std::string& message);
    std::int64_t step() const { return m_step; }
    double time() const { return m_time; }
    std::int64_t particle() const { return m_particle; }

private:
    std::int64_t m_step;
    double m_time;
    std::int64_t m_particle;
};

}  // namespace rockslide
