// cuspidal merge: joins the outputs of batch shards (or of several runs) into one file, without
// duplicates, sorted by input line then L1 (exact value). Lines are copied verbatim.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>

#include "apps/cli/args.hpp"
#include "apps/cli/commands.hpp"
#include "apps/batch/batch.hpp"

namespace cuspidal {

namespace {

struct Entry {
  batch::Key key;
  batch::Kind kind;
  std::string text;
  bool has_value = false;
  mpq_class L1;  // for the order
  size_t seq = 0;
};

// A finished result beats an error, which beats a timeout (a rerun with a longer --timeout).
int rank(batch::Kind k) { return k == batch::Kind::Result ? 0 : k == batch::Kind::Error ? 1 : 2; }

std::string without_time(const std::string& line) {
  const size_t p = line.rfind(",\"time_ms\":");
  return p == std::string::npos ? line : line.substr(0, p);
}

}  // namespace

int run_merge(const std::vector<std::string>& argv) {
  FlagSet flags("merge");
  std::string output;
  bool quiet = false;
  std::vector<std::string> inputs;
  flags.text("--output", output, "the merged file, written all or nothing")->required();
  flags.boolean("--quiet", quiet, "no summary");
  flags.add_option("inputs", inputs, "the shard outputs (JSON Lines) to merge")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  if (!flags.parse_args(argv)) return kExitOk;
  if (output.empty()) throw InputError("--output", "is required");
  if (inputs.empty()) throw InputError("inputs", "no shard files given (merge --output ALL.jsonl SHARD.jsonl ...)");

  std::map<batch::Key, Entry> best;
  size_t seq = 0;
  long lines_in = 0, torn = 0, invalid = 0, duplicates = 0, conflicts = 0;
  for (const auto& path : inputs) {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw InputError(path, std::string("cannot read: ") + std::strerror(errno));
    std::string line;
    long n = 0;
    while (std::getline(f, line)) {
      ++n;
      if (f.eof()) {
        ++torn;
        std::cerr << "cuspidal merge: " << path << ": ignoring an incomplete last line " << n
                  << " (a killed shard? finish it with batch --resume first)\n";
        break;
      }
      ++lines_in;
      const auto p = batch::parse_output_line(line);
      if (!p) {
        ++invalid;
        std::cerr << "cuspidal merge: " << path << ":" << n << ": not a batch output line, skipped\n";
        continue;
      }
      Entry e{p->key, p->kind, line, false, mpq_class(), seq++};
      if (e.key.has_L1) {
        try {
          e.L1 = parse_exact_number(e.key.L1, "L1");
          e.has_value = true;
        } catch (const InputError&) {
        }
      }
      auto it = best.find(e.key);
      if (it == best.end()) {
        best.emplace(e.key, std::move(e));
        continue;
      }
      ++duplicates;
      if (rank(e.kind) < rank(it->second.kind)) {
        it->second = std::move(e);
      } else if (e.kind == batch::Kind::Result && it->second.kind == batch::Kind::Result &&
                 without_time(e.text) != without_time(it->second.text)) {
        ++conflicts;
        std::cerr << "cuspidal merge: " << path << ":" << n << ": a different result for line " << e.key.line
                  << " L1 " << e.key.L1 << " than an earlier file; the first is kept\n";
      }
    }
    if (f.bad()) throw InputError(path, "read error");
  }

  std::vector<const Entry*> order;
  for (const auto& [k, e] : best) order.push_back(&e);
  std::sort(order.begin(), order.end(), [](const Entry* a, const Entry* b) {
    if (a->key.line != b->key.line) return a->key.line < b->key.line;
    if (a->key.has_L1 != b->key.has_L1) return !a->key.has_L1;
    if (a->has_value && b->has_value && a->L1 != b->L1) return a->L1 < b->L1;
    if (a->key.L1 != b->key.L1) return a->key.L1 < b->key.L1;
    if (a->key.id_json != b->key.id_json) return a->key.id_json < b->key.id_json;
    return a->seq < b->seq;
  });

  // Written to a temporary file in the same directory, synced, renamed: all or nothing.
  const std::string tmp = output + ".merge-" + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw InputError("--output", "cannot create '" + tmp + "': " + std::strerror(errno));
  std::string buf;
  auto flush = [&]() {
    size_t off = 0;
    while (off < buf.size()) {
      const ssize_t k = ::write(fd, buf.data() + off, buf.size() - off);
      if (k < 0 && errno == EINTR) continue;
      if (k < 0) {
        ::close(fd);
        ::unlink(tmp.c_str());
        throw std::runtime_error("cannot write '" + tmp + "': " + std::strerror(errno));
      }
      off += size_t(k);
    }
    buf.clear();
  };
  long results = 0, errors = 0, timeouts = 0;
  for (const Entry* e : order) {
    buf += e->text;
    buf += '\n';
    if (buf.size() > (1u << 20)) flush();
    (e->kind == batch::Kind::Result ? results : e->kind == batch::Kind::Error ? errors : timeouts)++;
  }
  flush();
  if (::fsync(fd) != 0 || ::close(fd) != 0 || ::rename(tmp.c_str(), output.c_str()) != 0) {
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot write '" + output + "': " + std::strerror(errno));
  }
  if (!quiet)
    std::cerr << "cuspidal merge: " << inputs.size() << " files, " << lines_in << " lines -> " << output << ": "
              << order.size() << " lines (" << results << " results, " << errors << " errors, " << timeouts
              << " timeouts); " << duplicates << " duplicates dropped" << (conflicts ? " (" : "")
              << (conflicts ? std::to_string(conflicts) + " conflicting" : "") << (conflicts ? ")" : "") << ", "
              << invalid << " invalid and " << torn << " incomplete lines skipped\n";
  return kExitOk;
}

}  // namespace cuspidal
