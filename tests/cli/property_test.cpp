// Properties of the whole `vepro` command line, over the options the program itself lists (--list-numeric-options):
// every numeric option of every subcommand at the edges of the number line, and every output named as an input or
// as another output. A value outside the option's range exits 2 naming the option with nothing written; no value
// crashes, exits 70 or hangs.
#include <gtest/gtest.h>

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace fs = std::filesystem;

extern char** environ;

namespace {

const std::string kVepro = VEPRO_EXECUTABLE;

// A process that runs longer than this hangs (generous: the suite also runs under ASan on a loaded machine).
constexpr auto kHang = std::chrono::seconds(30);
// A server given a valid value serves until stopped: it is stopped after this.
constexpr auto kServerGrace = std::chrono::seconds(2);

struct Outcome {
  int exit_code = -1;  // -1: killed by a signal (signal set), -2: timed out and killed
  int signal = 0;
  double seconds = 0;
  std::string err;
};

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs vepro with `args` (no shell), stdin from /dev/null, stdout discarded, stderr kept.
Outcome run_vepro(const std::vector<std::string>& args, const fs::path& err_file, std::chrono::milliseconds limit) {
  std::vector<std::string> argv_text{kVepro};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  const auto start = std::chrono::steady_clock::now();
  Outcome o;
  if (posix_spawn(&pid, kVepro.c_str(), &actions, nullptr, argv.data(), environ) != 0) {
    posix_spawn_file_actions_destroy(&actions);
    o.err = "cannot start " + kVepro;
    return o;
  }
  posix_spawn_file_actions_destroy(&actions);
  int status = 0;
  bool timed_out = false;
  for (;;) {
    const pid_t done = waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (std::chrono::steady_clock::now() - start > limit) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (timed_out) o.exit_code = -2;
  else if (WIFEXITED(status)) o.exit_code = WEXITSTATUS(status);
  else o.signal = WTERMSIG(status);
  o.err = slurp(err_file);
  return o;
}

// An argument of a base command line: a positional (name without a leading '-'), an option with a value, or a flag.
struct Arg {
  std::string name, value;
};
using Line = std::vector<Arg>;

std::vector<std::string> render(const Line& line, const fs::path& out) {
  std::vector<std::string> argv;
  for (const Arg& a : line) {
    std::string value = a.value;
    if (const auto at = value.find("{out}"); at != std::string::npos) value.replace(at, 5, out.string());
    if (a.name[0] != '-') {
      argv.push_back(value);
    } else {
      argv.push_back(a.name);  // "--name=value" comes whole in the name
      if (!a.value.empty()) argv.push_back(value);
    }
  }
  return argv;
}

// `line` with `name` set to `value` (added when absent). Values that look like options ("-1") go as --name=value.
Line with(Line line, const std::string& name, const std::string& value) {
  for (Arg& a : line)
    if (a.name == name) {
      a.value = value;
      return line;
    }
  line.push_back({name, value});
  return line;
}

std::vector<std::string> command_words(const std::string& command) {
  std::vector<std::string> words;
  std::istringstream in(command);
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

struct NumberOption {
  std::string command, option, min, max, kind, arity;
};

struct Listing {
  std::vector<std::string> commands;
  std::vector<NumberOption> numbers;
  std::vector<std::string> unvalidated;
  std::map<std::string, std::vector<std::string>> inputs, outputs;
  std::set<std::pair<std::string, std::string>> folders;
};

Listing read_listing(const fs::path& dir) {
  const std::string command = kVepro + " --list-numeric-options > " + (dir / "listing.txt").string();
  EXPECT_EQ(std::system(command.c_str()), 0);
  Listing l;
  std::istringstream in(slurp(dir / "listing.txt"));
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> f;
    std::istringstream fields(line);
    for (std::string x; std::getline(fields, x, '\t');) f.push_back(x);
    if (f.empty()) continue;
    if (f[0] == "command") l.commands.push_back(f.at(1));
    else if (f[0] == "number") l.numbers.push_back({f.at(1), f.at(2), f.at(3), f.at(4), f.at(5), f.at(6)});
    else if (f[0] == "unvalidated") l.unvalidated.push_back(f.at(1) + " " + f.at(2) + " (" + f.at(3) + ")");
    else if (f[0] == "input") l.inputs[f.at(1)].push_back(f.at(2));
    else if (f[0] == "output") {
      l.outputs[f.at(1)].push_back(f.at(2));
      if (f.at(3) == "folder") l.folders.insert({f.at(1), f.at(2)});
    }
  }
  return l;
}

// Whether `text` is inside [min, max] as the option reads it: decimals (reals) or digits (whole numbers) only.
bool in_range(const NumberOption& n, const std::string& text) {
  if (text.empty()) return false;
  const bool whole = n.kind == "whole";
  std::size_t i = text[0] == '-' || text[0] == '+';
  if (i == text.size()) return false;
  for (; i < text.size(); ++i) {
    const char c = text[i];
    if (!(std::isdigit(static_cast<unsigned char>(c)) || (!whole && (c == '.' || c == 'e' || c == 'E' || c == '-' || c == '+')))) return false;
  }
  const long double v = std::strtold(text.c_str(), nullptr), lo = std::strtold(n.min.c_str(), nullptr),
                    hi = std::strtold(n.max.c_str(), nullptr);
  return v >= lo && v <= hi;
}

const std::vector<std::string> kEdges{"nan", "inf", "-inf", "0", "-0", "-1", "1e308", "-1e308", "2147483648", "9223372036854775808", ""};

class CliProperty : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("vepro-cli-property-" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_ / "in");
    const fs::path in = root_ / "in";
    std::ofstream(in / "drawing.svg")
        << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"20mm\" height=\"20mm\" viewBox=\"0 0 20 20\"><rect x=\"2\" y=\"2\" width=\"16\" height=\"16\"/></svg>\n";
    std::ofstream(in / "holes.svg")
        << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"20mm\" height=\"20mm\" viewBox=\"0 0 20 20\"><circle cx=\"6\" cy=\"6\" r=\"1.5\"/>"
           "<circle cx=\"14\" cy=\"12\" r=\"1.5\"/></svg>\n";
    std::ofstream(in / "profile.csv") << "x,z\n0,0\n10,-1\n20,0\n";
    std::ofstream(in / "base.csv") << "set,x,y\n0,0,0\n0,10000,0\n0,10000,10000\n0,0,10000\n0,0,0\n";
    std::ofstream(in / "data.csv") << "x,y\n0,0\n5,3\n9,8\n12,15\n";
    std::ofstream(in / "script.txt") << "";
    std::ofstream(in / "prog.vasm") << "        DIM 3\n        SIL 10\n        NCR 2\n        ORG 0x100\n        SLI\n        SOE\n"
                                       "        MOV R(1), 0\n        MOV R(2), 0\n        MOV R(3), 5000\n        OUT C(0)\n        END\n";
    const std::string v = kVepro;
    ASSERT_EQ(std::system((v + " asm " + (in / "prog.vasm").string() + " -o " + (in / "prog.vbin").string() + " 2>/dev/null").c_str()), 0);
    ASSERT_EQ(std::system((v + " pocket " + (in / "drawing.svg").string() + " -o " + (root_ / "job").string() +
                           " --tool-diameter 2 --depth 1 >/dev/null 2>&1").c_str()), 0);
    fs::copy_file(root_ / "job" / "stream.csv", in / "stream.csv");
    ASSERT_EQ(std::system((v + " dy10 encode " + (in / "data.csv").string() + " -o " + (in / "data.dy10").string()).c_str()), 0);
    listing_ = read_listing(root_);
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  // A valid command line of every subcommand, with its inputs and every output inside the case's folder {out}.
  static std::map<std::string, Line> base_lines() {
    const std::string in = (root_ / "in").string() + "/";
    const std::string dead = "127.0.0.1:1";  // nothing listens there: clients fail fast after parsing
    return {
        {"asm", {{"source", in + "prog.vasm"}, {"-o", "{out}/p.vbin"}, {"-l", "{out}/p.lst"}}},
        {"disasm", {{"object", in + "prog.vbin"}, {"-o", "{out}/p.vasm"}}},
        {"run", {{"program", in + "prog.vbin"}, {"-o", "{out}/s.csv"}, {"--trace", "{out}/t.txt"}}},
        {"debug", {{"program", in + "prog.vbin"}, {"--script", in + "script.txt"}}},
        {"dap", {}},
        {"dy10 encode", {{"input", in + "data.csv"}, {"-o", "{out}/d.dy10"}}},
        {"dy10 decode", {{"input", in + "data.dy10"}, {"-o", "{out}/d.csv"}}},
        {"dy10 info", {{"input", in + "data.dy10"}}},
        {"offset", {{"base", in + "base.csv"}, {"-r", "100"}, {"-o", "{out}/o.csv"}, {"--plot", "{out}/o.svg"}}},
        {"import", {{"drawing", in + "drawing.svg"}, {"--cpm", "1000"}, {"--step", "100"}, {"-o", "{out}/b.csv"}}},
        {"pocket", {{"drawing", in + "drawing.svg"}, {"-o", "{out}/job"}, {"--tool-diameter", "2"}, {"--depth", "1"}}},
        {"profile", {{"drawing", in + "drawing.svg"}, {"-o", "{out}/job"}, {"--tool-diameter", "2"}, {"--depth", "1"}}},
        {"engrave", {{"drawing", in + "drawing.svg"}, {"-o", "{out}/job"}, {"--tool-diameter", "0.5"}, {"--depth", "0.2"}}},
        {"drill", {{"drawing", in + "holes.svg"}, {"-o", "{out}/job"}, {"--tool-diameter", "3"}, {"--depth", "1"}}},
        {"finish", {{"profile", in + "profile.csv"}, {"-o", "{out}/job"}, {"--tool-diameter", "2"}, {"--length", "5"}, {"--stepover", "1"}}},
        {"check", {{"stream", in + "stream.csv"}, {"--base", in + "base.csv"}, {"--tool-diameter", "2"}}},
        {"gcode", {{"stream", in + "stream.csv"}, {"-o", "{out}/g.ngc"}}},
        {"plot", {{"stream", in + "stream.csv"}, {"-o", "{out}/p.svg"}}},
        {"view", {{"stream", in + "stream.csv"}, {"-o", "{out}/v.html"}, {"--base", in + "base.csv"}}},
        // An address this machine does not have: serve fails to listen right after parsing.
        {"serve", {{"--listen", "192.0.2.1:1"}, {"--token", "t"}}},
        {"upload", {{"address", dead}, {"program", in + "prog.vbin"}}},
        {"watch", {{"address", dead}, {"-o", "{out}/w.csv"}}},
        {"feed", {{"address", dead}, {"F", "0.5"}}},
        {"status", {{"address", dead}}},
        {"stop", {{"address", dead}}},
    };
  }
  static bool serves(const std::string& command) { return command == "dap"; }  // with a valid --port it waits for a client

  static inline fs::path root_;
  static inline Listing listing_;
};

std::vector<std::string> full_argv(const std::string& command, const Line& line, const fs::path& out) {
  std::vector<std::string> argv = command_words(command);
  for (std::string& a : render(line, out)) argv.push_back(std::move(a));
  return argv;
}

// The command line of `line` with `option` set to `value`: as --option=value, so that "-1" is a value and not an
// option; a positional value starting with '-' comes after "--", as a shell user writes it.
std::vector<std::string> edge_argv(const NumberOption& option, const Line& line, const std::string& value, const fs::path& out) {
  std::vector<std::string> argv = command_words(option.command), named, positional;
  Line args;
  for (const Arg& a : line)
    if (a.name != option.option) args.push_back(a);
  if (option.option[0] == '-') args.push_back({option.option + "=" + value, ""});
  else args = with(line, option.option, value);
  for (const Arg& a : args) {
    const std::vector<std::string> words = render(Line{a}, out);
    auto& to = a.name[0] == '-' ? named : positional;
    to.insert(to.end(), words.begin(), words.end());
  }
  argv.insert(argv.end(), named.begin(), named.end());
  if (!value.empty() && value[0] == '-' && option.option[0] != '-') argv.push_back("--");
  argv.insert(argv.end(), positional.begin(), positional.end());
  return argv;
}

std::string shown(const std::vector<std::string>& argv) {
  std::string s = "vepro";
  for (const std::string& a : argv) s += " '" + a + "'";
  return s;
}

// Runs `cases` on a few threads; each gets its own empty folder.
template <class Case, class Check>
void run_parallel(const std::vector<Case>& cases, const fs::path& dir, Check check) {
  std::atomic<std::size_t> next{0};
  std::mutex report;
  const unsigned threads = std::clamp(std::thread::hardware_concurrency(), 2u, 4u);
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t)
    pool.emplace_back([&] {
      for (std::size_t k; (k = next++) < cases.size();) {
        const fs::path out = dir / std::to_string(k);
        fs::create_directories(out);
        std::vector<std::string> failures = check(cases[k], out);
        std::lock_guard lock(report);
        for (const std::string& f : failures) ADD_FAILURE() << f;
      }
    });
  for (std::thread& t : pool) t.join();
}

bool empty_folder(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename() != "stderr") return false;
  return true;
}

TEST_F(CliProperty, EveryNumericOptionGoesThroughTheValidationLayer) {
  EXPECT_TRUE(listing_.unvalidated.empty()) << "numeric options CLI11 converts itself (declare them with cli/number_option.h): "
                                            << ::testing::PrintToString(listing_.unvalidated);
  EXPECT_GE(listing_.numbers.size(), 60u);
  const auto lines = base_lines();
  for (const std::string& c : listing_.commands) EXPECT_TRUE(lines.count(c)) << "subcommand without a base command line in this test: " << c;
  for (const auto& [c, line] : lines)
    EXPECT_NE(std::find(listing_.commands.begin(), listing_.commands.end(), c), listing_.commands.end()) << "no such subcommand: " << c;
}

TEST_F(CliProperty, EveryNumericOptionAtTheEdges) {
  struct Case {
    NumberOption option;
    std::string value;
  };
  std::vector<Case> cases;
  for (const NumberOption& n : listing_.numbers)
    for (const std::string& v : kEdges) cases.push_back({n, v});
  const auto lines = base_lines();
  std::atomic<int> refused{0};
  std::atomic<long> slowest_ms{0};
  run_parallel(cases, root_ / "edges", [&](const Case& c, const fs::path& out) {
    std::vector<std::string> failures;
    const auto line = lines.find(c.option.command);
    if (line == lines.end()) return failures;  // reported by the coverage test
    const std::vector<std::string> argv = edge_argv(c.option, line->second, c.value, out);
    const bool inside = in_range(c.option, c.value);
    const auto limit = inside && serves(c.option.command) ? kServerGrace : std::chrono::duration_cast<std::chrono::seconds>(kHang);
    const Outcome o = run_vepro(argv, out / "stderr", std::chrono::duration_cast<std::chrono::milliseconds>(limit));
    long ms = static_cast<long>(o.seconds * 1000);
    for (long seen = slowest_ms; ms > seen && !slowest_ms.compare_exchange_weak(seen, ms);) {}
    const std::string what = shown(argv) + " (" + c.option.min + ".." + c.option.max + "): exit " + std::to_string(o.exit_code) +
                             (o.signal ? " signal " + std::to_string(o.signal) : "") + ", stderr: " + o.err;
    if (o.signal) failures.push_back("killed by a signal: " + what);
    if (o.exit_code == 70) failures.push_back("exit 70: " + what);
    if (o.exit_code == -2 && !(inside && serves(c.option.command))) failures.push_back("hangs: " + what);
    if (!inside) {
      ++refused;
      if (o.exit_code != 2) failures.push_back("a value outside the range is not refused with exit 2: " + what);
      if (o.err.find(c.option.option) == std::string::npos) failures.push_back("the error does not name the option: " + what);
      if (!empty_folder(out)) failures.push_back("something was written: " + what);
    }
    return failures;
  });
  EXPECT_GT(refused.load(), static_cast<int>(cases.size() / 2));
  std::cout << cases.size() << " cases, " << refused.load() << " refused, slowest " << slowest_ms.load() << " ms\n";
}

TEST_F(CliProperty, NoOutputOverAnInputOrAnotherOutput) {
  struct Case {
    std::string command;
    Line line;
    std::string kind;  // "input" (the output named `input`) or "outputs" (two outputs naming one file)
    std::string output, input;
  };
  const auto lines = base_lines();
  std::vector<Case> cases;
  auto value_of = [](const Line& line, const std::string& name) {
    for (const Arg& a : line)
      if (a.name == name) return a.value;
    return std::string();
  };
  int commands_with_outputs = 0;
  for (const auto& [command, outputs] : listing_.outputs) {
    const auto line = lines.find(command);
    if (line == lines.end()) continue;
    ++commands_with_outputs;
    auto given_as = [&](const std::string& option) {  // the spelling the base line uses (-o for --output)
      for (const Arg& a : line->second)
        if (a.name == option || (option == "--output" && a.name == "-o") || (option == "--listing" && a.name == "-l") ||
            (option == "--radius" && a.name == "-r"))
          return a.name;
      return option;
    };
    for (const std::string& out : outputs) {
      for (const std::string& in : listing_.inputs[command]) {
        const std::string path = value_of(line->second, given_as(in));
        if (path.empty()) continue;  // an input this base line does not give
        cases.push_back({command, with(line->second, given_as(out), path), "input", out, path});
      }
      for (const std::string& other : outputs)
        if (other != out && !listing_.folders.count({command, out}) && !listing_.folders.count({command, other}))
          cases.push_back({command, with(with(line->second, given_as(out), "{out}/same.txt"), given_as(other), "{out}/same.txt"), "outputs", out, other});
    }
  }
  EXPECT_GE(commands_with_outputs, 10);
  std::map<std::string, std::string> before;
  for (const auto& e : fs::directory_iterator(root_ / "in")) before[e.path().string()] = slurp(e.path());
  run_parallel(cases, root_ / "files", [&](const Case& c, const fs::path& out) {
    std::vector<std::string> failures;
    const std::vector<std::string> argv = full_argv(c.command, c.line, out);
    const Outcome o = run_vepro(argv, out / "stderr", std::chrono::duration_cast<std::chrono::milliseconds>(kHang));
    const std::string what = shown(argv) + ": exit " + std::to_string(o.exit_code) + ", stderr: " + o.err;
    if (o.exit_code != 2) failures.push_back("not refused with exit 2: " + what);
    // Two outputs are never called "the input"; an output over an input may also be refused for its name (plot -o x.csv).
    const std::string expected = c.kind == "input" ? "error: " : "name the same file";
    if (o.err.find(expected) == std::string::npos || (c.kind == "outputs" && o.err.find("the input") != std::string::npos))
      failures.push_back("the error does not say '" + expected + "': " + what);
    if (!empty_folder(out)) failures.push_back("something was written: " + what);
    return failures;
  });
  for (const auto& [path, text] : before) EXPECT_EQ(slurp(path), text) << path << " was overwritten";
  std::cout << cases.size() << " cases\n";
}

// The cases of the issue that asked for these rules, each refused as the rules say.
TEST_F(CliProperty, TheReportedCasesAreRefused) {
  const std::string in = (root_ / "in").string() + "/";
  fs::create_directories(root_ / "reported");
  const fs::path err = root_ / "reported" / "stderr";
  struct Expect {
    std::vector<std::string> argv;
    std::string message;
  };
  fs::copy_file(in + "stream.csv", root_ / "reported" / "s.svg", fs::copy_options::overwrite_existing);
  const std::string svg_stream = (root_ / "reported" / "s.svg").string();
  const std::vector<Expect> cases{
      {{"check", in + "stream.csv", "--stock-top", "nan"}, "vepro check: error: --stock-top nan: not a number; must be in -1000..1000 mm"},
      {{"check", in + "stream.csv", "--cpm", "0"}, "vepro check: error: --cpm 0: must be in 1..100000 counts/mm"},
      {{"pocket", in + "drawing.svg", "-o", (root_ / "reported" / "job").string(), "--tool-diameter", "2", "--depth", "1e7"},
       "vepro pocket: error: --depth 1e7: must be in 0.001..1000 mm"},
      {{"pocket", in + "drawing.svg", "-o", (root_ / "reported" / "job").string(), "--tool-diameter", "2", "--depth", "1", "--feed", ""},
       "vepro pocket: error: --feed '': not a number"},
      {{"pocket", in + "drawing.svg", "-o", (root_ / "reported" / "job").string(), "--tool-diameter", "2", "--depth", "1", "--step", "0"},
       "vepro pocket: error: --step 0: must be in 1..10000 um"},
      {{"offset", in + "base.csv", "-r", "1,,2"}, "vepro offset: error: --radius 1,,2: an empty item"},
      {{"feed", "127.0.0.1:1", "nan"}, "vepro feed: error: F nan: not a number; must be in -1..1"},
      {{"plot", svg_stream, "-o", svg_stream}, "would overwrite the input " + svg_stream},
      {{"plot", in + "stream.csv", "-o", "-"}, "vepro plot: error: -o -: plots are files"},
      {{"plot", in + "stream.csv", "-o", (root_ / "reported" / "c.jpg").string()}, "an image type vepro does not write"},
      {{"view", in + "stream.csv", "-o", in + "stream.csv"}, "would overwrite the input " + in + "stream.csv (stream)"},
      {{"pocket", "--strokes", "x"}, "vepro pocket: error: --strokes x: must be one of outline, centerline, ignore"},
      {{"-v"}, "vepro: error: unknown option '-v'"},
  };
  for (const Expect& e : cases) {
    const Outcome o = run_vepro(e.argv, err, std::chrono::duration_cast<std::chrono::milliseconds>(kHang));
    EXPECT_EQ(o.exit_code, 2) << shown(e.argv) << ": " << o.err;
    EXPECT_NE(o.err.find(e.message), std::string::npos) << shown(e.argv) << ": " << o.err;
    EXPECT_EQ(o.err.find("not in range"), std::string::npos) << o.err;  // CLI11's own range text
  }
  EXPECT_FALSE(fs::exists(root_ / "reported" / "job"));
  EXPECT_EQ(slurp(svg_stream), slurp(in + "stream.csv"));
}

// `vepro view -o -` writes the page to standard output, not to a file named "-".
TEST_F(CliProperty, ViewWritesToStandardOutput) {
  fs::create_directories(root_ / "stdout");
  const std::string page = (root_ / "stdout" / "page.html").string();
  const std::string command = "cd " + (root_ / "stdout").string() + " && " + kVepro + " view " + (root_ / "in" / "stream.csv").string() +
                              " -o - > " + page;
  ASSERT_EQ(std::system(command.c_str()), 0);
  EXPECT_FALSE(fs::exists(root_ / "stdout" / "-"));
  EXPECT_NE(slurp(page).find("<!DOCTYPE html>"), std::string::npos);
}

// `plot --pass N --level M` with pass N on another level is an error, not an empty picture with exit 0.
TEST_F(CliProperty, PlotPassAndLevelThatSelectNothingAreRefused) {
  const fs::path dir = root_ / "pass-level";
  fs::create_directories(dir);
  // Two passes, each a square at its own depth (1 and 2 mm), a retract between them: pass 1 on level 1, pass 2 on 2.
  const std::string stream = (dir / "stream.csv").string();
  {
    std::ofstream out(stream);
    out << "t,x,y,z,plc,rapid,event\n";
    int t = 0;
    const auto row = [&](int x, int y, int z, bool rapid) { out << t++ << ',' << x << ',' << y << ',' << z << ",0," << rapid << ",\n"; };
    row(0, 0, 5000, true);
    for (const int depth : {-1000, -2000}) {
      row(0, 0, 2000, true);
      for (const auto& [x, y] : {std::pair{0, 0}, {4000, 0}, {4000, 4000}, {0, 4000}, {0, 0}}) row(x, y, depth, false);
      row(0, 0, 2000, false);
      row(0, 0, 5000, true);
    }
  }
  const std::string picture = (dir / "p.svg").string();
  const Outcome two = run_vepro({"plot", stream, "-o", picture, "--level", "2", "--pass", "1"}, dir / "stderr", std::chrono::seconds(30));
  EXPECT_EQ(two.exit_code, 1) << two.err;
  EXPECT_NE(two.err.find("--pass 1: run 1 lies on level 1, not on --level 2: together they select nothing"), std::string::npos) << two.err;
  EXPECT_FALSE(fs::exists(picture));
  const Outcome one = run_vepro({"plot", stream, "-o", picture, "--level", "1", "--pass", "1"}, dir / "stderr", std::chrono::seconds(30));
  EXPECT_EQ(one.exit_code, 0) << one.err;
  EXPECT_TRUE(fs::exists(picture));
}

// The syntax of a number: decimal with an optional sign, point and exponent; nothing else.
TEST_F(CliProperty, NumbersAreDecimalsAndNothingElse) {
  const std::string stream = (root_ / "in" / "stream.csv").string();
  const fs::path err = root_ / "syntax.err";
  for (const std::string good : {"2", "+2", "2.", ".5", "2.50", "5e-1", "1E1", "+2e0"}) {
    const Outcome o = run_vepro({"check", stream, "--clearance=" + good}, err, std::chrono::seconds(30));
    EXPECT_NE(o.exit_code, 2) << good << ": " << o.err;
  }
  for (const std::string bad : {"0x10", "1e", "e1", "1 ", " 1", "+", "-", ".", "1.5.2", "1,5", "2mm", "1e+", "nan(1)", "infinity", "\xef\xbc\x91"}) {
    const Outcome o = run_vepro({"check", stream, "--clearance=" + bad}, err, std::chrono::seconds(30));
    EXPECT_EQ(o.exit_code, 2) << "'" << bad << "': " << o.err;
    EXPECT_NE(o.err.find("vepro check: error: --clearance " + bad + ": not a number; must be in 0.01..1000 mm"), std::string::npos) << o.err;
  }
  // Whole numbers are digits only: 1e1 and 2.0 are no tool number.
  for (const std::string bad : {"1e1", "2.0", "0x3"}) {
    const Outcome o = run_vepro({"pocket", (root_ / "in" / "drawing.svg").string(), "-o", (root_ / "syntax-job").string(), "--tool-diameter", "2",
                                 "--depth", "1", "--tool=" + bad}, err, std::chrono::seconds(30));
    EXPECT_EQ(o.exit_code, 2) << bad << ": " << o.err;
    EXPECT_NE(o.err.find("--tool " + bad + ": not a whole number; must be in 0..63"), std::string::npos) << o.err;
  }
  EXPECT_FALSE(fs::exists(root_ / "syntax-job"));
}

}  // namespace
