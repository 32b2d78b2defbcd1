// run.cpp — `suite run`'s orchestration: checks, OUT and --resume, the
// worker pool, signals, the journal and the final files. See run.h.
#include "suite/run.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "cli/output_file.h"
#include "cli/usage_error.h"
#include "suite/candidate.h"
#include "suite/manifest.h"
#include "suite/run_outputs.h"
#include "suite/run_record.h"
#include "suite/run_test.h"
#include "suite/sha256.h"
#include "suite/summary.h"

namespace tessera::suite {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Set by SIGINT/SIGTERM (a lock-free atomic store is async-signal-safe).
std::atomic<bool> gSignalled{false};
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void onStopSignal(int) { gSignalled.store(true); }

// SIGINT and SIGTERM handlers for the run's duration, the previous ones
// back afterwards (the in-process tests run several suites in one process).
class StopSignals {
 public:
  StopSignals() {
    gSignalled.store(false);
    struct sigaction sa {};
    sa.sa_handler = onStopSignal;
    sigemptyset(&sa.sa_mask);
    ::sigaction(SIGINT, &sa, &oldInt_);
    ::sigaction(SIGTERM, &sa, &oldTerm_);
  }
  ~StopSignals() {
    ::sigaction(SIGINT, &oldInt_, nullptr);
    ::sigaction(SIGTERM, &oldTerm_, nullptr);
  }

 private:
  struct sigaction oldInt_ {}, oldTerm_ {};
};

std::string readText(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw cli::FileError(file, "cannot read");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

bool nonEmptyDirectory(const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(dir, ec))) return false;
  if (!fs::is_directory(dir, ec)) throw cli::FileError(dir, "exists and is not a directory");
  return fs::directory_iterator(dir, ec) != fs::directory_iterator();
}

struct Shared {
  std::mutex mutex;
  std::condition_variable changed;
  std::vector<TestResult> finished;
  std::size_t next = 0, running = 0;
  std::string error;  // the first I/O failure of a worker
};

}  // namespace

int runSuite(const RunOptions& o, std::ostream& out, std::ostream& err) {
  const char* who = "tessera suite run: ";
  try {
    checkFraction(o.fraction);
    if (o.timeout <= 0) throw cli::UsageError("--timeout: must be > 0");
    const CandidateTemplate candidate = CandidateTemplate::parse(o.candidate);
    const RegexSet include = includeSet(o.include);
    RunRecord record;
    record.tessera = TESSERA_VERSION;
    record.label = o.label;
    record.candidate = o.candidate;
    record.fraction = o.fraction.count;
    record.fractionStart = o.fraction.start;
    record.include = o.include;
    record.timeout = o.timeout;
    record.flakeReruns = o.flakeReruns;
    RegexSet skips, flakes;
    for (const fs::path& f : o.skips) {
      addRegexFile(skips, f);
      record.skipsSha256.push_back(sha256File(f));
    }
    for (const fs::path& f : o.flakes) {
      addRegexFile(flakes, f);
      record.flakesSha256.push_back(sha256File(f));
    }
    std::map<std::string, Status> baseline;
    if (o.baseline) {
      const std::string text = readText(*o.baseline);
      baseline = parseBaseline(text, o.baseline->string());
      record.baselineSha256 = sha256Hex(text);
    }
    const Manifest manifest = readManifest(o.corpus);
    record.manifestSha256 = manifest.sha256;
    record.manifestTests = testNames(manifest);
    // The references first (the design: a run refuses a corpus whose hashes differ).
    const std::vector<HashMismatch> bad = verifyManifest(manifest);
    if (!bad.empty()) {
      err << who << (manifest.dir / bad.front().path).string()
          << (bad.front().actual.empty() ? ": missing or unreadable" : ": SHA-256 differs from the manifest") << " ("
          << bad.size() << " file(s) differ; see tessera suite verify)\n";
      return 2;
    }
    const std::vector<std::string> selected = selectNames(record.manifestTests, o.fraction, include);
    if (selected.empty()) throw cli::UsageError("no test selected (--fraction, --include-tests)");

    std::error_code ec;
    const fs::path outDir = fs::absolute(o.out).lexically_normal();
    std::vector<TestResult> previous;
    if (nonEmptyDirectory(outDir)) {
      if (!o.resume) throw cli::UsageError("-o: " + outDir.string() + " is not empty (--resume continues the run in it)");
      const RunRecord before = readRunJson(outDir / "run.json");
      std::string shown;
      if (const auto field = firstDifference(before, record, &shown)) {
        throw cli::UsageError("--resume: " + (outDir / "run.json").string() + " differs in '" + *field + "': " + shown);
      }
      if (fs::exists(outDir / "journal.csv")) previous = readJournal(outDir / "journal.csv", true);
    } else {
      fs::create_directories(outDir, ec);
      if (ec) throw cli::FileError(outDir, "cannot create: " + ec.message());
      writeStaged(outDir / "run.json", runJsonText(record));
    }
    std::set<std::string> done;
    for (const TestResult& r : previous) done.insert(r.test);
    std::map<std::string, const ManifestTest*> byName;
    for (const ManifestTest& t : manifest.tests) byName[t.name] = &t;
    std::vector<const ManifestTest*> pending;
    for (const std::string& name : selected) {
      if (!done.count(name)) pending.push_back(byName.at(name));
    }

    Journal journal(outDir / "journal.csv");
    StopSignals signals;
    TestRunContext context;
    context.manifest = &manifest;
    context.candidate = &candidate;
    context.skips = &skips;
    context.flakes = &flakes;
    context.baseline = &baseline;
    context.outDir = outDir;
    context.timeout = o.timeout;
    context.killGrace = o.killGrace;
    context.flakeReruns = o.flakeReruns;
    context.keepImages = o.keepImages;
    context.stop = &gSignalled;

    Shared shared;
    const auto start = Clock::now();
    auto worker = [&] {
      for (;;) {
        const ManifestTest* test = nullptr;
        {
          std::lock_guard lock(shared.mutex);
          if (gSignalled.load() || !shared.error.empty() || shared.next >= pending.size()) return;
          test = pending[shared.next++];
          ++shared.running;
        }
        std::optional<TestResult> result;
        std::string failure;
        try {
          result = runOneTest(context, *test);
          if (result) journal.append(*result);
        } catch (const std::exception& e) {
          failure = test->name + ": " + e.what();
          gSignalled.store(true);  // an I/O failure in OUT stops the run as a signal would
        }
        std::lock_guard lock(shared.mutex);
        --shared.running;
        if (result) shared.finished.push_back(std::move(*result));
        if (!failure.empty() && shared.error.empty()) shared.error = failure;
        shared.changed.notify_all();
      }
    };
    unsigned jobs = o.jobs > 0 ? unsigned(o.jobs) : std::max(1u, std::thread::hardware_concurrency());
    jobs = std::max(1u, std::min<unsigned>(jobs, unsigned(std::max<std::size_t>(pending.size(), 1))));
    std::vector<std::thread> threads;
    for (unsigned i = 0; i < jobs; ++i) threads.emplace_back(worker);

    auto line = [&] {
      std::vector<TestResult> all = previous;
      all.insert(all.end(), shared.finished.begin(), shared.finished.end());
      const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
      const std::size_t finished = shared.finished.size(), left = pending.size() - std::min(pending.size(), finished);
      const double remaining = finished ? elapsed / double(finished) * double(left) : -1;
      return statusLine(countStatuses(all), elapsed, remaining);
    };
    {
      std::unique_lock lock(shared.mutex);
      auto lastLine = Clock::now();
      // Until every test is done, or after a stop the last running one has ended
      // (a worker takes a test and counts it running under this lock).
      while (shared.finished.size() < pending.size() && !(gSignalled.load() && shared.running == 0)) {
        shared.changed.wait_for(lock, std::chrono::milliseconds(100));
        // deqp-runner's status line every 2 s, on a terminal only.
        if (o.progress && Clock::now() - lastLine >= std::chrono::seconds(2)) {
          out << line() << "\n" << std::flush;
          lastLine = Clock::now();
        }
      }
    }
    for (std::thread& t : threads) t.join();
    const bool interrupted = gSignalled.load() && shared.error.empty();

    std::vector<TestResult> results = previous;
    results.insert(results.end(), shared.finished.begin(), shared.finished.end());
    std::set<std::string> have;
    for (const TestResult& r : results) have.insert(r.test);
    for (const std::string& name : selected) {
      if (!have.count(name)) results.push_back(TestResult{name, Status::Missing, 0, 0, "not-run", {}});
    }
    // work/ and logs/ stay only when they hold something (a non-Pass test).
    fs::remove(outDir / "work", ec);
    fs::remove(outDir / "logs", ec);
    writeRunOutputs(outDir, results, runJson(record), o.label);
    out << line() << "\n" << finalSummary(results, o.summaryLimit);
    if (!shared.error.empty()) {
      err << who << shared.error << "\n";
      return 2;
    }
    if (interrupted) {
      err << who << "interrupted: " << shared.finished.size() << " test(s) journaled this time, the rest Missing (--resume continues)\n";
      return 130;
    }
    std::size_t ran = 0, noDevice = 0;
    bool allSuccess = true;
    for (const TestResult& r : results) {
      allSuccess = allSuccess && isSuccess(r.status);
      if (r.attempts > 0) ++ran;
      if (r.attempts > 0 && r.reason == "no-device") ++noDevice;
    }
    if (ran > 0 && noDevice == ran) {
      err << who << "the candidate reported no device (exit 3) on every test it ran\n";
      return 3;
    }
    return allSuccess ? 0 : 1;
  } catch (const std::exception& e) {  // usage errors (cli::UsageError) included: exit 2 either way
    err << who << e.what() << "\n";
    return 2;
  }
}

}  // namespace tessera::suite
