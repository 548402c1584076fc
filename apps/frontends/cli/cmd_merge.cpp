// cuspidal merge: the command line of batch::merge_outputs (apps/analyses/batch/merge.hpp).
#include <iostream>

#include "apps/analyses/batch/batch.hpp"
#include "apps/analyses/batch/merge.hpp"
#include "apps/frontends/cli/args.hpp"
#include "apps/frontends/cli/commands.hpp"

namespace cuspidal {

int run_merge(const std::vector<std::string>& argv) {
  FlagSet flags("merge");
  std::string output;
  bool quiet = false;
  std::vector<std::string> inputs;
  flags.text("--output", output, "the merged file, written all or nothing (CSV when the name ends in .csv)")->required();
  flags.boolean("--quiet", quiet, "no summary");
  flags.add_option("inputs", inputs, "the shard outputs (JSON Lines) to merge")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  if (!flags.parse_args(argv)) return kExitOk;
  if (output.empty()) throw InputError("--output", "is required");
  if (inputs.empty()) throw InputError("inputs", "no shard files given (merge --output ALL.jsonl SHARD.jsonl ...)");

  batch::MergeStats st;
  try {
    st = batch::merge_outputs(inputs, output, [](const std::string& warning) {
      std::cerr << "cuspidal merge: " << warning << "\n";
    });
  } catch (const batch::RunInputError& e) {
    throw InputError("--output", e.problem());
  }
  if (!quiet)
    std::cerr << "cuspidal merge: " << st.files << " files, " << st.lines_in << " lines -> " << output << ": "
              << st.lines_out << " lines (" << st.results << " results, " << st.errors << " errors, " << st.timeouts
              << " timeouts); " << st.duplicates << " duplicates dropped"
              << (st.conflicts ? " (" + std::to_string(st.conflicts) + " conflicting)" : "") << ", " << st.invalid
              << " invalid and " << st.torn << " incomplete lines skipped\n";
  return kExitOk;
}

}  // namespace cuspidal
