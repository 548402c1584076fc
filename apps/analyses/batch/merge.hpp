// `merge`: joins the outputs of batch shards (or of several runs) into one file, without
// duplicates, sorted by input line then L1 (exact value). Lines are copied verbatim; a finished
// result beats an error, which beats a timeout (a rerun with a longer timeout).
#pragma once
#include <functional>
#include <string>
#include <vector>

namespace cuspidal {
namespace batch {

struct MergeStats {
  long files = 0, lines_in = 0, lines_out = 0;
  long results = 0, errors = 0, timeouts = 0;
  long duplicates = 0, conflicts = 0, invalid = 0, torn = 0;
};

// Reads every input (InputError naming the file when one cannot be read) and writes `output`
// all or nothing (RunInputError(OutputFile) when it cannot be created). `warn` receives one
// message per skipped or conflicting line (the caller decides where it goes).
MergeStats merge_outputs(const std::vector<std::string>& inputs, const std::string& output,
                         const std::function<void(const std::string&)>& warn);

}  // namespace batch
}  // namespace cuspidal
