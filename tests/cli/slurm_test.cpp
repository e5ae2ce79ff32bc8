// The Slurm recipe of docs/scale_out.md on a real Slurm: the test starts a private single-node
// cluster (munged, slurmctld and slurmd in the foreground, a minimal slurm.conf: no accounting,
// proctrack/linuxproc, task/none, its own ports, state and spool folders), submits a throttled
// job array of scripts/render_shard.sh tasks (--array=0-5%2), encodes with an afterok
// dependency, compares every frame with a one-process render byte for byte, and submits a shard
// with another --size into the same folder, which must exit 2. The daemons are stopped by PID.
// Skipped only when the Slurm and munge programs are not installed (scripts/setup.sh installs
// them) or when not run as root (slurmd starts every job as its user).
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <regex>
#include <thread>

#include "cli/cli_fixtures.h"
#include "support/child_process.h"

namespace flypath {
namespace {

using namespace cli_testing;
using flypath::testing::ChildProcess;
using flypath::testing::runProgram;
using Clock = std::chrono::steady_clock;

const std::filesystem::path kSourceDir =
    std::filesystem::path(FLYPATH_SOURCE_SCENES_DIR).parent_path();

const char* const kPrograms[] = {"/usr/sbin/munged",  "/usr/sbin/slurmctld", "/usr/sbin/slurmd",
                                 "/usr/bin/sbatch",   "/usr/bin/squeue",     "/usr/bin/sinfo",
                                 "/usr/bin/scontrol", "/usr/bin/scancel"};

// A TCP port nobody listens on now (the kernel's pick).
int freePort() {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t length = sizeof address;
    int port = 0;
    if (::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0 &&
        ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) == 0) {
        port = ntohs(address.sin_port);
    }
    ::close(fd);
    return port;
}

std::string shortHostName() {
    char name[256] = {};
    ::gethostname(name, sizeof name - 1);
    std::string host = name;
    return host.substr(0, host.find('.'));
}

std::string lastLines(const std::filesystem::path& file, std::size_t count = 15) {
    std::ifstream in(file);
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    std::string out;
    for (std::size_t i = lines.size() > count ? lines.size() - count : 0; i < lines.size(); ++i)
        out += "  " + lines[i] + "\n";
    return file.filename().string() + ":\n" + out;
}

// A private single-node Slurm cluster for the lifetime of the object.
class SingleNodeSlurm {
public:
    // The cluster's folders (state, spool, sockets, logs) go to a short private folder under
    // /tmp: Unix socket paths (munged's, slurmstepd's in the spool) have at most 107 characters,
    // too few for the build tree. Removed at the end.
    SingleNodeSlurm() {
        char folder[] = "/tmp/flypath-slurm-XXXXXX";
        if (::mkdtemp(folder) == nullptr) {
            why_ = "cannot make a folder under /tmp";
            return;
        }
        base_ = folder;
        const std::filesystem::path base = base_;
        for (const char* sub : {"munge", "state", "spool", "log", "etc"})
            std::filesystem::create_directories(base / sub);
        // munged asks that everyone may reach its socket's folder.
        namespace fs = std::filesystem;
        for (const fs::path& open : {base, base / "munge"}) {
            fs::permissions(open, fs::perms::owner_all | fs::perms::group_read |
                                      fs::perms::group_exec | fs::perms::others_read |
                                      fs::perms::others_exec);
        }
        // munged wants a private key of at least 32 bytes.
        {
            std::ifstream random("/dev/urandom", std::ios::binary);
            std::string key(1024, '\0');
            random.read(key.data(), std::streamsize(key.size()));
            writeText(base / "munge" / "munge.key", key);
        }
        std::filesystem::permissions(
            base / "munge" / "munge.key",
            std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
        const auto socket = base / "munge" / "munge.socket";
        munged_ = std::make_unique<ChildProcess>(
            "/usr/sbin/munged",
            std::vector<std::string>{"--foreground", "--force", "--socket=" + socket.string(),
                                     "--key-file=" + (base / "munge" / "munge.key").string(),
                                     "--pid-file=" + (base / "munge" / "munged.pid").string(),
                                     "--seed-file=" + (base / "munge" / "munged.seed").string(),
                                     "--log-file=" + (base / "log" / "munged.log").string()},
            base / "log" / "munged.out", base / "log" / "munged.out");
        const std::string host = shortHostName();
        const int cpus = int(std::thread::hardware_concurrency());
        const auto conf = base / "etc" / "slurm.conf";
        writeText(base / "etc" / "plugstack.conf", "");
        std::ofstream(conf)
            << "ClusterName=flypathtest\n"
            << "SlurmctldHost=" << host << "(127.0.0.1)\n"
            << "SlurmctldPort=" << freePort() << "\n"
            << "SlurmdPort=" << freePort() << "\n"
            << "SlurmUser=root\nSlurmdUser=root\n"
            << "AuthType=auth/munge\nCredType=cred/munge\n"
            << "AuthInfo=socket=" << socket.string() << "\n"
            << "StateSaveLocation=" << (base / "state").string() << "\n"
            << "SlurmdSpoolDir=" << (base / "spool").string() << "\n"
            << "SlurmctldPidFile=" << (base / "slurmctld.pid").string() << "\n"
            << "SlurmdPidFile=" << (base / "slurmd.pid").string() << "\n"
            << "SlurmctldLogFile=" << (base / "log" / "slurmctld.log").string() << "\n"
            << "SlurmdLogFile=" << (base / "log" / "slurmd.log").string() << "\n"
            << "PlugStackConfig=" << (base / "etc" / "plugstack.conf").string() << "\n"
            << "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\n"
            << "JobAcctGatherType=jobacct_gather/none\n"
            << "AccountingStorageType=accounting_storage/none\nJobCompType=jobcomp/none\n"
            << "MpiDefault=none\nMailProg=/bin/true\n"
            << "SelectType=select/cons_tres\nSelectTypeParameters=CR_CPU\n"
            << "SchedulerType=sched/backfill\n"
            << "SchedulerParameters=bf_interval=1,sched_min_interval=0\n"
            << "ReturnToService=2\nInactiveLimit=0\nKillWait=2\nMinJobAge=600\n"
            << "NodeName=" << host << " NodeAddr=127.0.0.1 CPUs=" << cpus
            << " RealMemory=1000 State=UNKNOWN\n"
            << "PartitionName=main Nodes=" << host << " Default=YES MaxTime=INFINITE State=UP\n";
        ::setenv("SLURM_CONF", conf.c_str(), 1);

        const auto start = Clock::now();
        while (!std::filesystem::exists(socket) && munged_->running() &&
               Clock::now() - start < std::chrono::seconds(20))
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
        if (!std::filesystem::exists(socket)) {
            why_ = "munged did not start\n" + lastLines(base / "log" / "munged.out") +
                   lastLines(base / "log" / "munged.log");
            return;
        }
        slurmctld_ = std::make_unique<ChildProcess>(
            "/usr/sbin/slurmctld", std::vector<std::string>{"-D", "-f", conf.string()},
            base / "log" / "slurmctld.out", base / "log" / "slurmctld.out");
        slurmd_ = std::make_unique<ChildProcess>(
            "/usr/sbin/slurmd", std::vector<std::string>{"-D", "-N", host, "-f", conf.string()},
            base / "log" / "slurmd.out", base / "log" / "slurmd.out");
        while (Clock::now() - start < std::chrono::seconds(60)) {
            if (!slurmctld_->running() || !slurmd_->running()) break;
            const CommandResult state = runProgram("/usr/bin/sinfo", {"-h", "-o", "%T"});
            if (state.exitCode == 0 && state.out == "idle\n") {
                startupSeconds_ = std::chrono::duration<double>(Clock::now() - start).count();
                return;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(100));
        }
        why_ = "the Slurm node did not come up\n" + logs();
    }

    ~SingleNodeSlurm() {
        if (slurmctld_ && slurmctld_->running()) {
            runProgram("/usr/bin/scancel", {"--full", "--user=root"});
            const auto start = Clock::now();
            while (Clock::now() - start < std::chrono::seconds(20)) {
                const CommandResult queue = runProgram("/usr/bin/squeue", {"-h"});
                if (queue.exitCode != 0 || queue.out.empty()) break;
                std::this_thread::sleep_for(std::chrono::milliseconds(100));
            }
        }
        // By PID, in the reverse order of starting; each waited for.
        if (slurmd_) slurmd_->stop(SIGTERM, std::chrono::seconds(20));
        if (slurmctld_) slurmctld_->stop(SIGTERM, std::chrono::seconds(20));
        if (munged_) munged_->stop(SIGTERM, std::chrono::seconds(20));
        ::unsetenv("SLURM_CONF");
        std::error_code ignored;
        if (!base_.empty()) std::filesystem::remove_all(base_, ignored);
    }

    bool up() const { return why_.empty(); }
    const std::string& why() const { return why_; }
    double startupSeconds() const { return startupSeconds_; }
    std::string logs() const {
        return lastLines(base_ / "log" / "slurmctld.out") +
               lastLines(base_ / "log" / "slurmctld.log") +
               lastLines(base_ / "log" / "slurmd.out") + lastLines(base_ / "log" / "slurmd.log");
    }

    // Submits with sbatch --parsable; the job id.
    std::string submit(const std::vector<std::string>& options) {
        const CommandResult result = runProgram("/usr/bin/sbatch", args({"--parsable"}, options));
        EXPECT_EQ(result.exitCode, 0) << describe(result) << logs();
        std::string id = result.out.substr(0, result.out.find_first_of(";\n"));
        return id;
    }

    // Waits until nothing of the job is queued or running; false on timeout.
    bool waitFor(const std::string& job, std::chrono::seconds limit) {
        const auto start = Clock::now();
        while (Clock::now() - start < limit) {
            const CommandResult queue = runProgram("/usr/bin/squeue", {"-h", "-j", job});
            if (queue.exitCode == 0 && queue.out.empty()) return true;
            std::this_thread::sleep_for(std::chrono::milliseconds(200));
        }
        return false;
    }

    // "STATE EXIT" of every task of the job ("COMPLETED 0:0", "FAILED 2:0").
    std::vector<std::string> outcomes(const std::string& job) {
        const CommandResult show = runProgram("/usr/bin/scontrol", {"-o", "show", "job", job});
        std::vector<std::string> found;
        const std::regex pattern("JobState=(\\S+).* ExitCode=(\\S+)");
        std::istringstream lines(show.out);
        for (std::string line; std::getline(lines, line);) {
            std::smatch match;
            if (std::regex_search(line, match, pattern))
                found.push_back(match[1].str() + " " + match[2].str());
        }
        return found;
    }

private:
    std::filesystem::path base_;
    std::unique_ptr<ChildProcess> munged_, slurmctld_, slurmd_;
    std::string why_;
    double startupSeconds_ = 0.0;
};

TEST(Slurm, AThrottledJobArrayRendersTheSameFramesAsOneProcess) {
    for (const char* program : kPrograms) {
        if (!std::filesystem::exists(program))
            GTEST_SKIP() << program
                         << " is not installed (scripts/setup.sh installs slurm-wlm "
                            "and munge)";
    }
    if (::geteuid() != 0) GTEST_SKIP() << "slurmd needs root";
    const auto testStart = Clock::now();
    TempDir work;
    const auto scene = writeSmallScene(work.path());
    const auto path = work / "path.json";
    const CommandResult plan = runFlypath({"plan", scene.string(), "-o", path.string(), "-q"});
    ASSERT_EQ(plan.exitCode, 0) << describe(plan);
    const std::vector<std::string> settings = {"--size", "64x36", "--spp",     "1",
                                               "--fps",  "6",     "--seconds", "2"};
    const auto reference = work / "reference";
    const CommandResult one = runFlypath(
        args(args({"render", path.string(), "-o", reference.string(), "-q"}, settings), {}));
    ASSERT_EQ(one.exitCode, 0) << describe(one);

    SingleNodeSlurm slurm;
    ASSERT_TRUE(slurm.up()) << slurm.why();
    std::printf("[ slurm    ] node up in %.2f s\n", slurm.startupSeconds());

    // The recipe of docs/scale_out.md: the script itself is the batch script (Slurm runs a copy of
    // it from its spool folder), one CPU per task, a log per task. The script finds flypath through
    // the job's command path; FLYPATH names it only when the build is not the source tree's build/.
    const auto script = kSourceDir / "scripts" / "render_shard.sh";
    const bool defaultBuild = std::filesystem::equivalent(std::filesystem::path(FLYPATH_BINARY),
                                                          kSourceDir / "build" / "flypath");
    const std::string exportList =
        defaultBuild ? "ALL" : std::string("ALL,FLYPATH=") + FLYPATH_BINARY;
    const auto frames = work / "frames";
    std::filesystem::create_directories(work / "logs");
    const std::string array =
        slurm.submit(args({"--array=0-5%2", "--cpus-per-task=1", "--chdir=" + work.path().string(),
                           "--export=" + exportList, "--output=logs/render_%A_%a.log",
                           script.string(), path.string(), frames.string(), "6"},
                          settings));
    ASSERT_FALSE(array.empty());
    // The encode job, held until every task exits 0.
    const std::string encode =
        slurm.submit({"--dependency=afterok:" + array, "--chdir=" + work.path().string(),
                      "--output=logs/encode_%j.log",
                      "--wrap=" + std::string(FLYPATH_BINARY) + " encode " + frames.string() +
                          " -o " + (work / "fly.mp4").string()});
    ASSERT_TRUE(slurm.waitFor(array, std::chrono::seconds(240))) << slurm.logs();
    ASSERT_TRUE(slurm.waitFor(encode, std::chrono::seconds(120))) << slurm.logs();

    std::string taskLogs;
    for (const auto& name : folderEntries(work / "logs"))
        taskLogs += lastLines(work / "logs" / name);
    const std::vector<std::string> tasks = slurm.outcomes(array);
    EXPECT_EQ(tasks, std::vector<std::string>(6, "COMPLETED 0:0")) << taskLogs << slurm.logs();
    EXPECT_EQ(slurm.outcomes(encode), std::vector<std::string>{"COMPLETED 0:0"}) << taskLogs;
    EXPECT_TRUE(std::filesystem::exists(work / "fly.mp4")) << taskLogs;
    // Every task rendered its shard on the one CPU it asked for (Slurm's task/none binds none).
    for (int i = 0; i < 6; ++i) {
        const std::string log =
            readFile(work / "logs" / ("render_" + array + "_" + std::to_string(i) + ".log"));
        EXPECT_NE(log.find("shard " + std::to_string(i) + "/6, 2 of 12 frames, 1 threads"),
                  std::string::npos)
            << log;
    }
    // Byte for byte the frames (and manifest) of the one-process render.
    const std::vector<std::string> names = folderEntries(reference);
    EXPECT_EQ(folderEntries(frames), names);
    for (const auto& name : names)
        EXPECT_TRUE(readFile(frames / name) == readFile(reference / name)) << name << " differs";

    // A shard with another size into the same folder is refused: exit 2, frames untouched.
    const std::string other = slurm.submit(
        args({"--array=0-1", "--chdir=" + work.path().string(), "--export=" + exportList,
              "--output=logs/other_%a.log", script.string(), path.string(), frames.string(), "2"},
             {"--size", "32x18", "--spp", "1", "--fps", "6", "--seconds", "2"}));
    ASSERT_TRUE(slurm.waitFor(other, std::chrono::seconds(120))) << slurm.logs();
    EXPECT_EQ(slurm.outcomes(other), std::vector<std::string>(2, "FAILED 2:0"));
    const std::string refused = readFile(work / "logs" / "other_0.log");
    EXPECT_NE(refused.find("size 64x36 (this render: 32x18)"), std::string::npos) << refused;
    EXPECT_EQ(folderEntries(frames), names);
    for (const auto& name : names)
        EXPECT_TRUE(readFile(frames / name) == readFile(reference / name)) << name;
    std::printf("[ slurm    ] whole test %.1f s\n",
                std::chrono::duration<double>(Clock::now() - testStart).count());
}

}  // namespace
}  // namespace flypath
