// merge_command.cpp — see merge_command.h.
#include "suite/merge_command.h"

#include <algorithm>
#include <map>
#include <optional>
#include <set>
#include <vector>

#include "cli/command_line.h"
#include "cli/output_file.h"
#include "suite/run_outputs.h"
#include "suite/run_record.h"
#include "suite/selection.h"
#include "suite/summary.h"

namespace tessera::suite {

namespace {

namespace fs = std::filesystem;
using cli::UsageError;

struct MergeWords {
  std::optional<std::string> out;
  std::vector<std::string> shards;
  bool requireComplete = false, help = false;
};

std::unique_ptr<CLI::App> mergeApp(MergeWords& w) {
  auto app = cli::makeApp("suite merge",
                          "Joins the OUT folders of sharded `tessera suite run`s (--fraction N\n"
                          "--fraction-start K) into OUT: results.csv, failures.csv, junit.xml and\n"
                          "report.html for the union, with each shard's images/ and logs/.",
                          "Exit status: 0 every test a success, 1 some unexpected result, 2 usage or\n"
                          "I/O error (different manifests or candidates, a test in two shards).\n"
                          "See suite/README.md.");
  cli::addValue(*app, "-o,--output", w.out, "OUT", "the merged folder (new or empty)");
  app->add_option("shards", w.shards, "the shards' OUT folders")->type_name("SHARD_OUT")->required();
  cli::addFlag(*app, "--require-complete", w.requireComplete,
               "every test of the fraction's N shards must have a row;\nthe missing ones are added as Missing");
  cli::addFlag(*app, "-h,--help", w.help, "show this help");
  return app;
}

void copyTree(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  if (!fs::exists(from, ec)) return;
  fs::create_directories(to.parent_path(), ec);
  fs::copy(from, to, fs::copy_options::recursive | fs::copy_options::overwrite_existing, ec);
  if (ec) throw cli::FileError(to, "cannot copy from " + from.string() + ": " + ec.message());
}

struct Shard {
  fs::path dir;
  RunRecord record;
  std::vector<TestResult> rows;
};

}  // namespace

std::string mergeHelp() {
  MergeWords w;
  return mergeApp(w)->help();
}

int runMergeCommand(std::span<const std::string> args, std::ostream& out, std::ostream& err) {
  const char* who = "tessera suite merge: ";
  try {
    MergeWords w;
    cli::parse(*mergeApp(w), args);
    if (w.help) {
      out << mergeHelp();
      return 0;
    }
    if (!w.out || w.out->empty()) throw UsageError("missing -o OUT");
    if (w.shards.empty()) throw UsageError("missing SHARD_OUT (a suite run's output folder)");
    std::vector<Shard> shards;
    std::map<std::string, fs::path> owner;
    for (const std::string& dir : w.shards) {
      Shard s{dir, readRunJson(fs::path(dir) / "run.json"), {}};
      const fs::path journal = fs::path(dir) / "journal.csv";
      if (fs::exists(journal)) s.rows = readJournal(journal, false);
      if (!shards.empty()) {
        const RunRecord& first = shards.front().record;
        if (s.record.manifestSha256 != first.manifestSha256) {
          throw UsageError(dir + "/run.json: manifest_sha256 " + s.record.manifestSha256 + " differs from " +
                           shards.front().dir.string() + "'s " + first.manifestSha256 + " (another corpus)");
        }
        if (s.record.candidate != first.candidate) {
          throw UsageError(dir + "/run.json: candidate '" + s.record.candidate + "' differs from " +
                           shards.front().dir.string() + "'s '" + first.candidate + "'");
        }
        if (w.requireComplete && (s.record.fraction != first.fraction || s.record.include != first.include)) {
          throw UsageError(dir + "/run.json: fraction or include differs from " + shards.front().dir.string() +
                           "'s (--require-complete needs one sharding)");
        }
      }
      for (const TestResult& r : s.rows) {
        if (auto [it, fresh] = owner.emplace(r.test, s.dir); !fresh) {
          throw UsageError("test '" + r.test + "' is in " + it->second.string() + " and in " + dir);
        }
      }
      shards.push_back(std::move(s));
    }

    const fs::path outDir = *w.out;
    std::error_code ec;
    if (fs::exists(outDir, ec) && fs::directory_iterator(outDir, ec) != fs::directory_iterator()) {
      throw UsageError("-o: " + outDir.string() + " is not empty");
    }
    fs::create_directories(outDir, ec);
    if (ec) throw cli::FileError(outDir, "cannot create: " + ec.message());

    std::vector<TestResult> results;
    for (const Shard& s : shards) {
      for (const TestResult& r : s.rows) {
        results.push_back(r);
        copyTree(s.dir / "images" / r.test, outDir / "images" / r.test);
        copyTree(s.dir / "logs" / r.test, outDir / "logs" / r.test);
      }
    }
    RunRecord merged = shards.front().record;
    if (w.requireComplete) {
      RegexSet include = includeSet(merged.include);
      for (int k = 1; k <= merged.fraction; ++k) {
        for (const std::string& name : selectNames(merged.manifestTests, Fraction{merged.fraction, k}, include)) {
          if (!owner.count(name)) results.push_back(TestResult{name, Status::Missing, 0, 0, "missing-shard", {}});
        }
      }
      merged.fraction = 1;
      merged.fractionStart = 1;
    }
    std::string journal;
    std::vector<TestResult> sorted = results;
    std::sort(sorted.begin(), sorted.end(), [](const TestResult& a, const TestResult& b) { return a.test < b.test; });
    for (const TestResult& r : sorted) journal += resultsCsvRow(r);
    writeStaged(outDir / "journal.csv", journal);
    writeStaged(outDir / "run.json", runJsonText(merged));
    writeRunOutputs(outDir, sorted, runJson(merged), merged.label);
    double seconds = 0;  // the shards' test time, all together
    for (const TestResult& r : sorted) seconds += r.duration;
    out << statusLine(countStatuses(sorted), seconds, -1) << "\n" << finalSummary(sorted, 25);
    for (const TestResult& r : sorted) {
      if (!isSuccess(r.status)) return 1;
    }
    return 0;
  } catch (const std::exception& e) {  // usage errors (cli::UsageError) included: exit 2 either way
    err << who << e.what() << "\n";
    return 2;
  }
}

}  // namespace tessera::suite
