// mmvo_eval: ATE / RPE / completeness of an estimated TUM trajectory against ground truth.
// Argument parsing only; the evaluation lives in libmmvo (mmvo/eval/*).
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "cli.h"
#include "mmvo/core/error.h"
#include "mmvo/core/file_paths.h"
#include "mmvo/core/logging.h"
#include "mmvo/core/text_output.h"
#include "mmvo/eval/evaluate.h"
#include "mmvo/eval/plot.h"
#include "mmvo/eval/report.h"

namespace {

constexpr const char* kUsage =
    "usage: mmvo_eval GT EST [--delta 1s|30f] [--rpe-convention evo|tum-script] [--align "
    "se3|sim3]\n"
    "                 [--max-diff 0.02] [--sequence DIR | --rgb-list FILE] [--json FILE] [--plot "
    "FILE.png]\n"
    "                 [--gt-header-lines N] [--log-level warn]\n"
    "  GT   ground truth, TUM format (timestamp tx ty tz qx qy qz qw)\n"
    "  EST  estimate, TUM format, optionally with '# origin <id>' lines before each new origin\n";

// The library parser of a flag's value as a CLI11 check, so that its error names the flag.
template <class Parse>
std::function<std::string(const std::string&)> CheckWith(Parse parse) {
  return [parse](const std::string& value) -> std::string {
    try {
      parse(value);
    } catch (const mmvo::InvalidInput& e) {
      return e.what();
    }
    return "";
  };
}

std::string Count(const std::string& v) {
  char* end = nullptr;
  const long x = std::strtol(v.c_str(), &end, 10);
  return (v.empty() || *end != '\0' || x < 0 || x > 1000000) ? "'" + v + "' is not a non-negative integer" : "";
}

struct Args {
  mmvo::EvalFiles files;
  mmvo::EvalOptions options;
  std::string json, plot, log_level = "warn";
};

Args ParseArgs(int argc, char** argv) {
  Args args;
  std::string sequence, rgb_list;
  mmvo_cli::Parser parser("mmvo_eval", kUsage);
  CLI::App& app = parser.app();
  app.add_option("GT", args.files.ground_truth)->required();
  app.add_option("EST", args.files.estimate)->required();
  app.add_option("--delta", args.options.rpe_delta)->check(CheckWith(mmvo::ParseRpeDelta));
  app.add_option("--rpe-convention", args.options.rpe_convention)->check(CheckWith(mmvo::ParseRpeConvention));
  app.add_option("--align", args.options.alignment)->check(CheckWith(mmvo::ParseAlignment));
  app.add_option("--max-diff", args.options.max_diff_s)->check(mmvo_cli::NumberIn(1e-6, 10.0));
  app.add_option("--gt-header-lines", args.options.gt_header_lines)->check(Count);
  auto* seq = app.add_option("--sequence", sequence);
  auto* list = app.add_option("--rgb-list", rgb_list);
  seq->excludes(list);
  app.add_option("--json", args.json);
  app.add_option("--plot", args.plot);
  app.add_option("--log-level", args.log_level);
  parser.Parse(argc, argv);
  args.files.frames = sequence.empty() ? rgb_list : sequence;
  return args;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Args args = ParseArgs(argc, argv);
    mmvo::SetLogLevel(args.log_level);
    mmvo::CheckOutputPaths({{args.json, "--json"}, {args.plot, "--plot"}},
                           {{args.files.ground_truth, "the ground truth"},
                            {args.files.estimate, "the estimate"},
                            {args.files.frames, "--sequence / --rgb-list"},
                            {args.files.frames + "/rgb.txt", "the sequence's rgb.txt"}});
    // Opened first: a path that cannot be written fails before the evaluation, and a failed run
    // leaves an earlier result in place (TextFileOutput).
    std::optional<mmvo::TextFileOutput> json;
    if (!args.json.empty()) json.emplace(args.json);
    const mmvo::EvaluationResult result = mmvo::EvaluateFiles(args.files, args.options);
    std::cout << mmvo::FormatEvaluationSummary(result);
    if (json) json->Write(mmvo::EvaluationJson(result));
    if (!args.plot.empty()) mmvo::WriteEvaluationPlot(args.plot, result);
    return 0;
  } catch (const mmvo::Error& e) {
    std::cerr << "mmvo_eval: " << e.what() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "mmvo_eval: unexpected error: " << e.what() << "\n";
  }
  return 2;
}
