// `rockslide sweep` and `rockslide backanalyse` with --jobs: the tiny-chute sweep
// (configs/sweep-tiny-chute.yaml) and a back-analysis on it, once with one run at a time and once
// with two child processes side by side, into separate output folders. Every result column of
// the tables is the same, bit for bit (wall times aside), and the runs that share a stage key
// computed it once (the stage lock, pipeline/StageLock.hpp). The same under `mpirun -np 2`, the
// runs spread over two MPI ranks (ensemble/MpiSlots.hpp).
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/types.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "pipeline/AtomicFile.hpp"
#include "tests/support/Cli.hpp"
#include "tests/support/Scratch.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using rockslide::readFile;
using rockslide::testing::runCli;

namespace {

const std::string kSweep = std::string(ROCKSLIDE_SOURCE_DIR) + "/configs/sweep-tiny-chute.yaml";
const std::string kConfig = std::string(ROCKSLIDE_SOURCE_DIR) + "/configs/diagnosis-chute.yaml";

// The table's rows without their wall times.
json resultColumns(const fs::path& table4Json) {
    json rows = json::parse(readFile(table4Json))["rows"];
    for (auto& r : rows) r.erase("wall_time_s");
    return rows;
}

// How many runs under `out` ran (computed) each stage, from their run.json.
std::map<std::string, int> computations(const fs::path& out) {
    std::map<std::string, int> n;
    for (const auto& e : fs::directory_iterator(out)) {
        const fs::path log = e.path() / "run.json";
        if (!fs::exists(log)) continue;
        const json run = json::parse(readFile(log));  // kept: the loop below reads into it
        for (const auto& s : run["stages"])
            if (s["status"] == "ran") ++n[s["stage"].get<std::string>()];
    }
    return n;
}

// Two ranks on this machine, whatever its core count, as root too (CI runs as root).
const std::string kMpirun = std::string(ROCKSLIDE_MPIEXEC) + " --allow-run-as-root --oversubscribe -np 2";

// The MPI ranks that started the runs under `out` (run.json's mpi_rank).
std::set<int> ranksOf(const fs::path& out) {
    std::set<int> ranks;
    for (const auto& e : fs::directory_iterator(out)) {
        const fs::path log = e.path() / "run.json";
        if (!fs::exists(log)) continue;
        const json run = json::parse(readFile(log));
        ranks.insert(run.contains("mpi_rank") ? run["mpi_rank"].get<int>() : -1);
    }
    return ranks;
}

}  // namespace

TEST(CliSweepJobs, TablesOfOneAndTwoJobsAreEqualAndSharedStagesRunOnce) {
    const fs::path dir = rockslide::testing::freshScratchDir("cli_sweep_jobs");
    const fs::path serial = dir / "serial", parallel = dir / "parallel";
    const auto one = runCli("sweep " + kSweep + " --jobs 1 --threads 1 --set output_dir=" + serial.string());
    ASSERT_EQ(one.code, 0) << one.output;
    const auto two = runCli("sweep " + kSweep + " --jobs 2 --threads 1 --set output_dir=" + parallel.string());
    ASSERT_EQ(two.code, 0) << two.output;
    EXPECT_NE(two.output.find("5/5"), std::string::npos) << two.output;  // progress: variants done/total

    const fs::path a = serial / "sweep-tiny-chute", b = parallel / "sweep-tiny-chute";
    EXPECT_EQ(readFile(a / "table4.csv"), readFile(b / "table4.csv"));
    const json rowsA = resultColumns(a / "table4.json"), rowsB = resultColumns(b / "table4.json");
    ASSERT_EQ(rowsA.size(), 5u);
    EXPECT_EQ(rowsA, rowsB);
    // Friction moves the run-out: the variants did run with their own values.
    EXPECT_NE(rowsA[0]["runout_m"], rowsA[2]["runout_m"]);

    // Five variants, four distinct simulations (wall friction 0.5 and bond strength 2 MPa are
    // the base config's own values); the terrain and source stages are shared by all.
    for (const fs::path& out : {serial, parallel}) {
        const auto n = computations(out);
        const std::map<std::string, int> expected = {{"terrain.site", 1}, {"terrain.ingest", 1}, {"terrain.mesh", 1},
                                                     {"terrain.products", 1}, {"source", 1}, {"simulate", 4},
                                                     {"analyse", 4}};
        EXPECT_EQ(n, expected) << out;
    }

    // The back-analysis between the sweep's friction 0.3 and 0.7 (their runs are in the cache),
    // two friction values a round: the same runs and answer with one job and with two.
    const double low = rowsA[0]["runout_m"], high = rowsA[2]["runout_m"];
    // A target off the middle: the first secant point is not the bracket's midpoint (the grid
    // point of a batch of 2), so the second round has two runs.
    const std::string target = std::to_string(0.3 * low + 0.7 * high);
    for (const fs::path& out : {serial, parallel}) {
        const std::string jobs = out == serial ? "1" : "2";
        const auto r = runCli("backanalyse " + kConfig + " --jobs " + jobs + " --threads 1 --batch 2 --max-runs 4" +
                              " --lower 0.3 --upper 0.7 --runout-field runout_m --tolerance-m 0.01 --target-runout " +
                              target + " --set output_dir=" + out.string());
        // Four runs cannot hit a 1 cm tolerance: "not converged" (exit 3) is the expected end.
        EXPECT_TRUE(r.code == 0 || r.code == 3) << r.output;
    }
    const json baA = json::parse(readFile(serial / "backanalysis" / "backanalysis.json"));
    const json baB = json::parse(readFile(parallel / "backanalysis" / "backanalysis.json"));
    EXPECT_EQ(baA, baB);
    ASSERT_EQ(baA["runs"].size(), 4u);
    EXPECT_EQ(baA["rounds"], 2);
    EXPECT_EQ(readFile(serial / "backanalysis" / "backanalysis.md"),
              readFile(parallel / "backanalysis" / "backanalysis.md"));
}

TEST(CliSweepJobs, AFailedRunFailsTheSweepNamingItsErrorAndItsLog) {
    // Every variant fails in its source stage (too few particles for the monitors), after the
    // configs have loaded: the error comes from the child runs, not from the validation.
    const fs::path out = rockslide::testing::freshScratchDir("cli_sweep_jobs_fail");
    const auto r = runCli("sweep " + kSweep + " --jobs 2 --threads 1 --set output_dir=" + out.string() +
                          " --set source.particle_count=10");
    EXPECT_NE(r.code, 0) << r.output;
    const fs::path log = out / "sweep-tiny-chute" / "logs" / "sweep-tiny-chute-wall_friction-0.3.log";
    EXPECT_NE(r.output.find("run 'sweep-tiny-chute-wall_friction-0.3' failed"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("raise source.particle_count"), std::string::npos) << r.output;  // the child's fix
    EXPECT_NE(r.output.find("log " + log.string()), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("(and 4 more)"), std::string::npos) << r.output;
    EXPECT_NE(readFile(log).find("stage source"), std::string::npos);
    EXPECT_FALSE(fs::exists(out / "sweep-tiny-chute" / "table4.csv"));  // no table from failed runs
}

TEST(CliSweepJobs, ASweepKilledInASimulationRunsOnFromItsStagesToTheSameTable) {
    // A sweep killed (SIGKILL, the whole process group: the sweep and its child run) while a
    // variant's simulate holds its stage lock, then run again on the same output folder: the
    // dead run's lock is taken over at once (its PID is gone on this host), the stages finished
    // before the kill are not computed again, nothing of the killed run is left behind, and the
    // table is the one an uninterrupted sweep writes.
    const fs::path dir = rockslide::testing::freshScratchDir("cli_sweep_jobs_kill");
    const fs::path whole = dir / "whole", killed = dir / "killed";
    const auto ref = runCli("sweep " + kSweep + " --jobs 1 --threads 1 --set output_dir=" + whole.string());
    ASSERT_EQ(ref.code, 0) << ref.output;

    // In its own session (setsid), so that its process group is its PID.
    const fs::path pidFile = dir / "sweep.pid";
    const std::string start = "cd " + dir.string() + " && (CI=true setsid " + ROCKSLIDE_CLI + " sweep " + kSweep +
                              " --jobs 1 --threads 1 --set output_dir=" + killed.string() + " > sweep.log 2>&1 & echo $! > " +
                              pidFile.string() + ")";
    ASSERT_EQ(std::system(start.c_str()), 0);
    const pid_t pid = static_cast<pid_t>(std::stol(readFile(pidFile)));
    bool locked = false;
    for (int k = 0; k < 6000 && !locked; ++k) {  // up to 60 s
        if (fs::exists(killed / ".stages"))
            for (const auto& e : fs::directory_iterator(killed / ".stages"))
                if (e.path().filename().string().rfind("simulate-", 0) == 0 && e.path().extension() == ".lock") locked = true;
        if (!locked) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ASSERT_TRUE(locked) << readFile(dir / "sweep.log");
    ASSERT_EQ(kill(-pid, SIGKILL), 0);
    // Until the group is gone (the killed processes are reaped by init once setsid's shell ends).
    for (int k = 0; k < 500 && kill(-pid, 0) == 0; ++k) std::this_thread::sleep_for(std::chrono::milliseconds(10));

    const auto again = runCli("sweep " + kSweep + " --jobs 1 --threads 1 --set output_dir=" + killed.string());
    ASSERT_EQ(again.code, 0) << again.output;
    EXPECT_EQ(resultColumns(killed / "sweep-tiny-chute" / "table4.json"),
              resultColumns(whole / "sweep-tiny-chute" / "table4.json"));
    EXPECT_EQ(readFile(killed / "sweep-tiny-chute" / "table4.csv"), readFile(whole / "sweep-tiny-chute" / "table4.csv"));
    // The terrain and source stages had finished before the kill: the second sweep ran none of
    // them; it ran the four simulations (the killed one again).
    const auto n = computations(killed);
    EXPECT_EQ(n.count("terrain.site"), 0u);
    EXPECT_EQ(n.count("source"), 0u);
    EXPECT_EQ(n.at("simulate"), 4);
    std::string logs;
    for (const auto& e : fs::directory_iterator(killed / "sweep-tiny-chute" / "logs")) logs += readFile(e.path());
    EXPECT_NE(logs.find("taking over the lock of"), std::string::npos) << logs;
    for (const auto& e : fs::directory_iterator(killed / ".stages")) {
        const std::string name = e.path().filename().string();
        EXPECT_EQ(name.find(".lock"), std::string::npos) << name;
        EXPECT_EQ(name.find(".tmp-"), std::string::npos) << name;
    }
}

TEST(CliSweepJobs, TwoMpiRanksGiveTheSerialTablesBitForBit) {
    const fs::path dir = rockslide::testing::freshScratchDir("cli_sweep_mpi");
    const fs::path serial = dir / "serial", ranks = dir / "ranks";
    const auto one = runCli("sweep " + kSweep + " --jobs 1 --threads 1 --set output_dir=" + serial.string());
    ASSERT_EQ(one.code, 0) << one.output;
    const auto two = runCli("sweep " + kSweep + " --threads 1 --set output_dir=" + ranks.string(), kMpirun);
    ASSERT_EQ(two.code, 0) << two.output;
    EXPECT_NE(two.output.find("2 ranks x 1 at a time"), std::string::npos) << two.output;
    EXPECT_NE(two.output.find("5/5"), std::string::npos) << two.output;  // rank 0's progress

    const fs::path a = serial / "sweep-tiny-chute", b = ranks / "sweep-tiny-chute";
    EXPECT_EQ(readFile(a / "table4.csv"), readFile(b / "table4.csv"));
    EXPECT_EQ(resultColumns(a / "table4.json"), resultColumns(b / "table4.json"));
    // Both ranks started runs, and every shared stage was computed once across them.
    EXPECT_EQ(ranksOf(ranks), (std::set<int>{0, 1}));
    EXPECT_EQ(ranksOf(serial), (std::set<int>{-1}));
    const std::map<std::string, int> expected = {{"terrain.site", 1}, {"terrain.ingest", 1}, {"terrain.mesh", 1},
                                                 {"terrain.products", 1}, {"source", 1}, {"simulate", 4},
                                                 {"analyse", 4}};
    EXPECT_EQ(computations(ranks), expected);

    // The batched back-analysis: the same rounds, runs and answer under the ranks as serially.
    const json rows = json::parse(readFile(a / "table4.json"))["rows"];
    const std::string target = std::to_string(0.3 * rows[0]["runout_m"].get<double>() + 0.7 * rows[2]["runout_m"].get<double>());
    const std::string args = "backanalyse " + kConfig + " --threads 1 --batch 2 --max-runs 4 --lower 0.3 --upper 0.7" +
                             " --runout-field runout_m --tolerance-m 0.01 --target-runout " + target;
    const auto baOne = runCli(args + " --jobs 1 --set output_dir=" + serial.string());
    EXPECT_TRUE(baOne.code == 0 || baOne.code == 3) << baOne.output;
    const auto baTwo = runCli(args + " --set output_dir=" + ranks.string(), kMpirun);
    EXPECT_TRUE(baTwo.code == 0 || baTwo.code == 3) << baTwo.output;
    const json baA = json::parse(readFile(serial / "backanalysis" / "backanalysis.json"));
    EXPECT_EQ(baA, json::parse(readFile(ranks / "backanalysis" / "backanalysis.json")));
    EXPECT_EQ(baA["runs"].size(), 4u);
}

TEST(CliSweepJobs, ABadKeyUnderMpirunFailsOnceBeforeAnyRunAndEndsEveryRank) {
    // Rank 0 refuses the config before it hands out a run; the serving rank is told to stop, so
    // the job ends (a hang would time the test out) with rank 0's error and exit code.
    const fs::path out = rockslide::testing::freshScratchDir("cli_sweep_mpi_bad");
    const auto r = runCli("sweep " + kSweep + " --set simulate.wall_fricton=0.4 --set output_dir=" + out.string(), kMpirun);
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("config error"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("wall_fricton"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out / ".stages"));  // nothing ran
}
