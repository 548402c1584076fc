// apps/edges/files on its own (apps/edges/files/files.hpp): bounded reading (read_input_file, LineReader),
// the kinds of file refused, check_output's refusals, and the all-or-nothing replacement of a
// file. Every expectation is the file system's own answer (stat, the bytes on disk, a plain
// split of the same text), never the module's.
#include <fcntl.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "algebra/exact_number.hpp"
#include "apps/edges/files/files.hpp"
#include "test_seed.hpp"

using namespace cuspidal;
namespace fs = std::filesystem;

namespace {

// A fresh folder, removed (with what is left in it) by the destructor.
struct TempDir {
  std::string path;
  TempDir() {
    char tmpl[] = "/tmp/cuspidal_files_test_XXXXXX";
    const char* d = ::mkdtemp(tmpl);
    if (!d) throw std::runtime_error("mkdtemp failed");
    path = d;
  }
  ~TempDir() {
    std::error_code ec;
    fs::permissions(path, fs::perms::owner_all, fs::perm_options::add, ec);
    for (const auto& e : fs::recursive_directory_iterator(path, ec))
      if (e.is_directory(ec)) fs::permissions(e.path(), fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(path, ec);
  }
  std::string operator/(const std::string& name) const { return path + "/" + name; }
};

void put(const std::string& path, const std::string& bytes) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << bytes;
  REQUIRE(f.good());
}

std::string get(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

bool exists(const std::string& path) {
  struct stat st;
  return ::lstat(path.c_str(), &st) == 0;
}

// The names in a folder (no . and ..), sorted.
std::vector<std::string> names_in(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

// Runs f and returns the InputError it throws (fails the test when it throws nothing else).
template <class F>
InputError input_error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  FAIL("no InputError was thrown");
  throw std::logic_error("unreachable");
}

// What a plain split at '\n' gives (the independent route for LineReader): the lines, and
// whether the last one ended with '\n'.
struct Split {
  std::vector<std::string> lines;
  bool last_complete = true;
};
Split plain_split(const std::string& text, bool strip_cr) {
  Split s;
  size_t at = 0;
  while (at < text.size()) {
    const size_t nl = text.find('\n', at);
    std::string line = text.substr(at, nl == std::string::npos ? std::string::npos : nl - at);
    if (strip_cr && !line.empty() && line.back() == '\r') line.pop_back();
    s.lines.push_back(line);
    if (nl == std::string::npos) {
      s.last_complete = false;
      break;
    }
    at = nl + 1;
  }
  return s;
}

files::Fd open_fd(const std::string& path) { return files::Fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC)); }

// Runs `body` in a child process without root's privileges (uid/gid 65534 when the test runs
// as root, itself otherwise); its exit status: 0 when body returned true.
template <class F>
int unprivileged(F&& body) {
  const pid_t pid = ::fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    if (::geteuid() == 0 && (::setgid(65534) != 0 || ::setuid(65534) != 0)) ::_exit(90);
    bool ok = false;
    try {
      ok = body();
    } catch (...) {
      ::_exit(91);
    }
    ::_exit(ok ? 0 : 1);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace

// ------------------------------------------------------------------------------- reading

TEST_CASE("files: read_input_file reads a file up to its limit and refuses one byte more, naming the field",
          "[files][read]") {
  TempDir dir;
  const std::string path = dir / "geometry.json";
  const size_t limit = 1000;
  // Exactly the limit: read, byte for byte (a text with every byte value, NUL included).
  std::string bytes;
  for (size_t i = 0; i < limit; ++i) bytes.push_back(char(i * 37 % 256));
  put(path, bytes);
  CHECK(files::read_input_file(path, "--geometry", limit) == bytes);
  CHECK(files::read_input_file(path, "--geometry", limit + 1) == bytes);

  // One byte over: refused, the field named, the limit said.
  put(path, bytes + "x");
  const InputError e = input_error_of([&] { files::read_input_file(path, "--geometry", limit); });
  CHECK(e.field() == "--geometry");
  CHECK(std::string(e.what()).find("--geometry") != std::string::npos);
  CHECK(e.problem().find("1000 bytes") != std::string::npos);

  // Over a block of the reader: a file of 200 KB against the project's 64 KiB geometry limit.
  put(path, std::string(200 * 1000, '7'));
  const InputError big = input_error_of([&] { files::read_input_file(path, "geometry file", files::kMaxGeometryFileBytes); });
  CHECK(big.field() == "geometry file");
  CHECK(big.problem().find("64 KiB") != std::string::npos);
  // The same file under a limit that holds it.
  CHECK(files::read_input_file(path, "geometry file", 200 * 1000).size() == 200 * 1000);

  // An empty file is read as empty.
  put(path, "");
  CHECK(files::read_input_file(path, "--geometry", limit).empty());
}

TEST_CASE("files: a directory, a device, a socket, a missing file and an empty name are refused at once, naming "
          "the field", "[files][read]") {
  TempDir dir;
  struct Case {
    std::string path, says;
  };
  // A listening socket in the folder.
  const std::string sock = dir / "s.sock";
  const int sfd = ::socket(AF_UNIX, SOCK_STREAM, 0);
  REQUIRE(sfd >= 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::strncpy(addr.sun_path, sock.c_str(), sizeof addr.sun_path - 1);
  REQUIRE(::bind(sfd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0);
  const std::vector<Case> cases = {{dir.path, "directory"},      {"/dev/zero", "device"},
                                   {"/dev/urandom", "device"},   {"/dev/null", "device"},
                                   {sock, ""},                   {dir / "missing.json", "cannot read"},
                                   {"", "empty file name"}};
  for (const auto& c : cases) {
    CAPTURE(c.path);
    const auto t0 = std::chrono::steady_clock::now();
    const InputError e = input_error_of([&] { files::read_input_file(c.path, "--input", files::kGiB); });
    // At once: /dev/zero read up to the limit would take seconds and a GiB.
    CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(2));
    CHECK(e.field() == "--input");
    CHECK(e.problem().find(c.says) != std::string::npos);
    // open_input refuses the same, and a LineReader never starts.
    CHECK_THROWS_AS(files::open_input(c.path, "--input"), InputError);
  }
  ::close(sfd);
}

TEST_CASE("files: a FIFO nobody writes reads as empty at once, a pipe's bytes are read to its end, bounded",
          "[files][read]") {
  TempDir dir;
  const std::string fifo = dir / "in.fifo";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  const auto t0 = std::chrono::steady_clock::now();
  CHECK(files::read_input_file(fifo, "--input", 100).empty());
  CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(2));

  // A writer present: its bytes (more than a pipe's buffer) arrive, then its close ends the read.
  const std::string payload(300 * 1000, 'p');
  for (const size_t limit : {payload.size(), payload.size() - 1}) {
    CAPTURE(limit);
    const int w = ::open(fifo.c_str(), O_RDWR | O_CLOEXEC);  // does not wait for a reader (Linux)
    REQUIRE(w >= 0);
    std::thread writer([&] {
      // Let the reader open first; write in pieces, then close.
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      files::write_all(w, payload.data(), payload.size());
      ::close(w);
    });
    std::string got;
    bool refused = false;
    try {
      got = files::read_input_file(fifo, "--input", limit);
    } catch (const InputError& e) {
      refused = true;
      CHECK(e.field() == "--input");
      // The reader is gone: the writer must not block on a full pipe.
      const int drain = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
      std::thread([drain] {
        char buf[65536];
        for (int i = 0; i < 400; ++i) {
          if (::read(drain, buf, sizeof buf) == 0) break;
          std::this_thread::sleep_for(std::chrono::milliseconds(5));
        }
        ::close(drain);
      }).join();
    }
    writer.join();
    if (limit == payload.size()) {
      CHECK_FALSE(refused);
      CHECK(got == payload);
    } else {
      CHECK(refused);
    }
  }
}

TEST_CASE("files: LineReader gives the lines of a plain split, CRLF stripped, too long lines cut and measured",
          "[files][read][lines]") {
  TempDir dir;
  const std::string path = dir / "records.jsonl";
  const unsigned long seed = cuspidal_test::seed(25007);
  INFO("seed " << seed);
  std::mt19937_64 rng(seed);
  for (int round = 0; round < 40; ++round) {
    CAPTURE(round);
    // Lines of random lengths (some across the reader's 64 KiB blocks), some ending in '\r',
    // some empty, the last one with or without its '\n'.
    const size_t max_line = 1 + rng() % 300;
    std::string text;
    const int n = int(rng() % 30);
    for (int i = 0; i < n; ++i) {
      size_t len = rng() % 4 == 0 ? rng() % (3 * max_line) : rng() % (max_line + 2);
      if (rng() % 17 == 0) len = 70000 + rng() % 70000;
      for (size_t k = 0; k < len; ++k) text.push_back(char('a' + rng() % 26));
      if (rng() % 3 == 0) text.push_back('\r');
      if (i + 1 < n || rng() % 2) text.push_back('\n');
    }
    put(path, text);
    for (const bool strip_cr : {false, true}) {
      CAPTURE(strip_cr);
      const Split expect = plain_split(text, strip_cr);
      files::LineReader reader(open_fd(path), "--input", max_line, files::kGiB, strip_cr);
      std::string line;
      bool complete = false, too_long = false;
      size_t k = 0;
      while (reader.next(line, &complete, &too_long)) {
        REQUIRE(k < expect.lines.size());
        const std::string& want = expect.lines[k];
        CHECK(reader.line_bytes() == want.size());
        CHECK(too_long == (want.size() > max_line));
        CHECK(line == want.substr(0, max_line));
        CHECK(complete == (k + 1 < expect.lines.size() || expect.last_complete));
        ++k;
      }
      CHECK(k == expect.lines.size());
      CHECK(reader.bytes_read() == text.size());
      // The end stays the end.
      CHECK_FALSE(reader.next(line, &complete, &too_long));
    }
  }
}

TEST_CASE("files: LineReader refuses a file over its total limit naming the field, exactly the limit is read",
          "[files][read][lines]") {
  TempDir dir;
  const std::string path = dir / "out.jsonl";
  std::string text;
  for (int i = 0; i < 5000; ++i) text += "{\"id\":" + std::to_string(i) + "}\n";
  put(path, text);
  {
    files::LineReader reader(open_fd(path), "--resume", 100, text.size());
    std::string line;
    bool complete, too_long;
    int n = 0;
    while (reader.next(line, &complete, &too_long)) ++n;
    CHECK(n == 5000);
  }
  files::LineReader reader(open_fd(path), "--resume", 100, text.size() - 1);
  std::string line;
  bool complete, too_long;
  const InputError e = input_error_of([&] {
    while (reader.next(line, &complete, &too_long)) {
    }
  });
  CHECK(e.field() == "--resume");
  CHECK(e.problem().find("limit") != std::string::npos);
}

// ------------------------------------------------------------------------------- writing

TEST_CASE("files: check_output refuses a directory, a missing folder, a file as folder, a socket, a block device, "
          "a long name and an empty name, naming the field", "[files][write]") {
  TempDir dir;
  put(dir / "plain", "x");
  const std::string sock = dir / "s.sock";
  const int sfd = ::socket(AF_UNIX, SOCK_STREAM, 0);
  REQUIRE(sfd >= 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::strncpy(addr.sun_path, sock.c_str(), sizeof addr.sun_path - 1);
  REQUIRE(::bind(sfd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0);
  std::vector<std::string> refused = {dir.path,
                                      dir / "no-such-folder/out.json",
                                      dir / "plain/out.json",
                                      sock,
                                      dir / std::string(201, 'n'),
                                      dir.path + std::string(4000, '/') + "x",
                                      ""};
  if (exists("/dev/loop0")) refused.push_back("/dev/loop0");
  // A dangling link into a missing folder: the link's target is what would be written.
  REQUIRE(::symlink((dir / "gone/target").c_str(), (dir / "dangling").c_str()) == 0);
  refused.push_back(dir / "dangling");
  // A loop of links.
  REQUIRE(::symlink((dir / "loop2").c_str(), (dir / "loop1").c_str()) == 0);
  REQUIRE(::symlink((dir / "loop1").c_str(), (dir / "loop2").c_str()) == 0);
  refused.push_back(dir / "loop1");
  for (const auto& path : refused) {
    CAPTURE(path.substr(0, 120));
    const InputError e = input_error_of([&] { files::check_output(path, "--out"); });
    CHECK(e.field() == "--out");
    CHECK_FALSE(e.problem().empty());
    // Nothing was created by the check.
  }
  CHECK(names_in(dir.path) == std::vector<std::string>{"dangling", "loop1", "loop2", "plain", "s.sock"});
  // 200 bytes a name is still accepted (the limit is inclusive), a new file in a folder too.
  CHECK_NOTHROW(files::check_output(dir / std::string(200, 'n'), "--out"));
  CHECK_FALSE(exists(dir / std::string(200, 'n')));
  ::close(sfd);
}

TEST_CASE("files: check_output on an unwritable folder or file is refused (as an unprivileged user)", "[files][write]") {
  TempDir dir;
  ::chmod(dir.path.c_str(), 0755);  // the unprivileged child may enter
  const std::string locked = dir / "locked";
  REQUIRE(::mkdir(locked.c_str(), 0555) == 0);
  put(dir / "readonly.json", "old");
  REQUIRE(::chmod((dir / "readonly.json").c_str(), 0444) == 0);
  const std::string open = dir / "open";
  REQUIRE(::mkdir(open.c_str(), 0777) == 0);
  ::chmod(open.c_str(), 0777);
  // 0: refused with InputError naming the field; 1: accepted; 2: something else was thrown.
  auto verdict = [](const std::string& path) {
    try {
      files::check_output(path, "--plot");
      return 1;
    } catch (const InputError& e) {
      return e.field() == "--plot" && !e.problem().empty() ? 0 : 2;
    } catch (...) {
      return 2;
    }
  };
  const int dropped = unprivileged([] { return true; });
  if (dropped == 90) {
    WARN("cannot drop root's privileges here (setuid refused): the unwritable cases are not run");
    return;
  }
  REQUIRE(dropped == 0);
  CHECK(unprivileged([&] { return verdict(locked + "/fig.svg") == 0; }) == 0);
  CHECK(unprivileged([&] { return verdict(dir / "readonly.json") == 0; }) == 0);
  // The control: the same user may write into a folder open to all.
  CHECK(unprivileged([&] { return verdict(open + "/fig.svg") == 1; }) == 0);
  CHECK(get(dir / "readonly.json") == "old");
}

TEST_CASE("files: check_output follows a symlink to its target, devices and FIFOs are written in place, or refused "
          "when a regular file is required", "[files][write]") {
  TempDir dir;
  put(dir / "real.json", "old");
  REQUIRE(::symlink("real.json", (dir / "link.json").c_str()) == 0);
  const files::OutputTarget t = files::check_output(dir / "link.json", "--out");
  CHECK_FALSE(t.in_place);
  struct stat a, b;
  REQUIRE(::stat(t.path.c_str(), &a) == 0);
  REQUIRE(::stat((dir / "real.json").c_str(), &b) == 0);
  CHECK((a.st_ino == b.st_ino && a.st_dev == b.st_dev));
  files::write_output(t, "new");
  // The link stays a link, its target holds the new bytes.
  struct stat l;
  REQUIRE(::lstat((dir / "link.json").c_str(), &l) == 0);
  CHECK(S_ISLNK(l.st_mode));
  CHECK(get(dir / "real.json") == "new");

  // A dangling link in an existing folder: its target is created.
  REQUIRE(::symlink("made.json", (dir / "dangling.json").c_str()) == 0);
  files::write_output_file(dir / "dangling.json", "--out", "made");
  CHECK(get(dir / "made.json") == "made");
  REQUIRE(::lstat((dir / "dangling.json").c_str(), &l) == 0);
  CHECK(S_ISLNK(l.st_mode));

  REQUIRE(::mkfifo((dir / "p.fifo").c_str(), 0600) == 0);
  for (const std::string& path : {std::string("/dev/null"), dir / "p.fifo"}) {
    CAPTURE(path);
    CHECK(files::check_output(path, "--out").in_place);
    const InputError e = input_error_of([&] { files::check_output(path, "--out", false); });
    CHECK(e.field() == "--out");
  }
  // In place means in place: /dev/null stays a device after a write.
  files::write_output_file("/dev/null", "--out", "discarded");
  struct stat n;
  REQUIRE(::stat("/dev/null", &n) == 0);
  CHECK(S_ISCHR(n.st_mode));
  // A FIFO nobody reads is an error, not a hang.
  const auto t0 = std::chrono::steady_clock::now();
  CHECK_THROWS_AS(files::write_output(files::check_output(dir / "p.fifo", "--out"), "x"), std::runtime_error);
  CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(2));
  // A full device: the write error is reported, not swallowed.
  if (exists("/dev/full")) CHECK_THROWS_AS(files::write_output_file("/dev/full", "--out", "x"), std::runtime_error);
}

TEST_CASE("files: a replacement is all or nothing: an interrupted write leaves the old file and no temporary file",
          "[files][write][replace]") {
  TempDir dir;
  const std::string target = dir / "result.jsonl";
  const std::string old = "the old file\n";
  put(target, old);
  REQUIRE(::chmod(target.c_str(), 0640) == 0);
  const std::string big(3 << 20, 'n');  // past the writer's buffer: the temporary file is on disk

  // An exception in the middle of a write (the computation failed after some output).
  std::string tmp;
  try {
    files::ReplacementFile f(target, ".tmp-");
    tmp = f.temporary_path();
    f.append(big);
    CHECK(exists(tmp));
    CHECK(get(target) == old);  // nothing under the name before commit
    throw std::runtime_error("the computation failed");
  } catch (const std::runtime_error&) {
  }
  CHECK(get(target) == old);
  CHECK_FALSE(exists(tmp));
  CHECK(names_in(dir.path) == std::vector<std::string>{"result.jsonl"});

  // The same through OutputWriter, the streamed form.
  {
    files::OutputWriter w(files::check_output(target, "--output"));
    w.append(big);
    w.append("more");
  }
  CHECK(get(target) == old);
  CHECK(names_in(dir.path) == std::vector<std::string>{"result.jsonl"});

  // A commit whose last step fails (the hook throws before the rename): the old file stays.
  {
    files::ReplacementFile f(target, ".tmp-");
    f.append("never\n");
    CHECK_THROWS(f.commit([](const std::string&) { throw std::runtime_error("lock refused"); }));
  }
  CHECK(get(target) == old);
  CHECK(names_in(dir.path) == std::vector<std::string>{"result.jsonl"});

  // A process killed outright in the middle of a write (no destructor runs): the old file stays;
  // its temporary file is left, and the next replacement of the same target removes it.
  int ready[2];
  REQUIRE(::pipe(ready) == 0);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    ::close(ready[0]);
    files::ReplacementFile f(target, ".tmp-");
    f.append(big);
    if (::write(ready[1], "w", 1) != 1) ::_exit(3);
    for (;;) ::pause();
  }
  ::close(ready[1]);
  char c = 0;
  REQUIRE(::read(ready[0], &c, 1) == 1);
  ::close(ready[0]);
  const std::string killed_tmp = target + ".tmp-" + std::to_string(pid);
  CHECK(exists(killed_tmp));
  ::kill(pid, SIGKILL);
  int status = 0;
  REQUIRE(::waitpid(pid, &status, 0) == pid);
  CHECK(get(target) == old);
  CHECK(exists(killed_tmp));

  // The completed replacement: the new bytes, the old permissions, nothing else in the folder.
  {
    files::ReplacementFile f(target, ".tmp-");
    CHECK_FALSE(exists(killed_tmp));  // removed when the new one was made
    f.append("the new file\n");
    f.append(big);
    CHECK(get(target) == old);
    f.commit();
  }
  CHECK(get(target) == "the new file\n" + big);
  struct stat st;
  REQUIRE(::stat(target.c_str(), &st) == 0);
  CHECK((st.st_mode & 07777) == 0640);
  CHECK(names_in(dir.path) == std::vector<std::string>{"result.jsonl"});
}

TEST_CASE("files: a signal handler that removes the temporary files leaves the old file and nothing else",
          "[files][write][replace]") {
  TempDir dir;
  const std::string target = dir / "figure.svg";
  put(target, "<svg>old</svg>");
  int ready[2];
  REQUIRE(::pipe(ready) == 0);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    ::close(ready[0]);
    struct sigaction sa {};
    sa.sa_handler = [](int) {
      files::remove_temporary_files();
      ::_exit(7);
    };
    ::sigaction(SIGTERM, &sa, nullptr);
    files::ReplacementFile f(target, ".tmp-");
    f.append(std::string(2 << 20, 's'));
    if (::write(ready[1], "w", 1) != 1) ::_exit(3);
    for (;;) ::pause();
  }
  ::close(ready[1]);
  char c = 0;
  REQUIRE(::read(ready[0], &c, 1) == 1);
  ::close(ready[0]);
  const std::string tmp = target + ".tmp-" + std::to_string(pid);
  CHECK(exists(tmp));
  ::kill(pid, SIGTERM);
  int status = 0;
  REQUIRE(::waitpid(pid, &status, 0) == pid);
  CHECK(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 7);
  CHECK_FALSE(exists(tmp));
  CHECK(get(target) == "<svg>old</svg>");
  CHECK(names_in(dir.path) == std::vector<std::string>{"figure.svg"});
}
