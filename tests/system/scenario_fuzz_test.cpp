// A seeded mutation fuzz of scenario files through the real commands: whatever a file
// holds, `coflow plan` and `coflow run` end with 0 (reached), 2 (bad input, one line on
// stderr naming it) or 3 (not reached), never with a crash, a hang or two lines.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <sstream>

#include "coflow/runtime/child_process.hpp"
#include "system_support.hpp"

namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using namespace coflow::testing::system;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream s(text);
  for (std::string l; std::getline(s, l);) out.push_back(l);
  return out;
}

// Mutations of a scenario's text, as a hostile or careless user would write them.
class Mutator {
 public:
  explicit Mutator(std::uint32_t seed) : rng_(seed) {}

  // `values_only`: only numbers change (the file stays a well-formed scenario), for runs.
  std::string mutate(const std::string& text, bool values_only) {
    std::vector<std::string> l = lines_of(text);
    const int ops = 1 + pick(values_only ? 2 : 3);
    for (int k = 0; k < ops; ++k) {
      const std::size_t i = static_cast<std::size_t>(pick(static_cast<int>(l.size())));
      const int op = values_only ? 0 : pick(10);
      switch (op) {
        case 0:
          number(l[i], values_only);
          break;
        case 1:
          l.erase(l.begin() + static_cast<long>(i));
          break;  // a key missing
        case 2:
          l.insert(l.begin() + static_cast<long>(i), l[i]);
          break;  // a key twice
        case 3:
          l.insert(l.begin() + static_cast<long>(i), indent(l[i]) + "sourc: natnet");
          break;  // unknown key
        case 4:
          value(l[i], pick_of({"~", "", "[1, 2]", "{a: 1}", "yes", "'3'", "0x10"}));
          break;
        case 5:
          l.push_back("---");
          l.push_back("name: second");
          break;  // a second document
        case 6:
          l[i] = indent(l[i]) + std::string(1, static_cast<char>(pick(32))) + "key\t\n: 1";
          break;
        case 7:
          l[i] = indent(l[i]) + std::string(static_cast<std::size_t>(20000 + pick(20000)), 'k') +
                 ": 1";
          break;
        case 8:
          l[i] = "  " + l[i];
          break;  // broken indentation
        default: {
          std::string all;
          for (const auto& x : l) all += x + "\n";
          return all.substr(
              0, static_cast<std::size_t>(pick(static_cast<int>(all.size()) + 1)));  // cut short
        }
      }
      if (l.empty()) break;
    }
    std::string out;
    for (const auto& x : l) out += x + "\n";
    return out;
  }

 private:
  int pick(int n) { return n <= 0 ? 0 : std::uniform_int_distribution<int>(0, n - 1)(rng_); }
  std::string pick_of(std::initializer_list<const char*> v) {
    return *(v.begin() + pick(static_cast<int>(v.size())));
  }
  static std::string indent(const std::string& line) {
    return line.substr(0, line.find_first_not_of(" -"));
  }
  void value(std::string& line, const std::string& v) {
    const auto colon = line.find(':');
    if (colon != std::string::npos) line = line.substr(0, colon + 1) + " " + v;
  }
  // Scales, negates or replaces the first number on the line.
  void number(std::string& line, bool plausible) {
    const auto at =
        line.find_first_of("0123456789", line.find(':') == std::string::npos ? 0 : line.find(':'));
    if (at == std::string::npos) return;
    auto end = line.find_first_not_of("0123456789.e-", at);
    if (end == std::string::npos) end = line.size();
    const double v = std::strtod(line.substr(at).c_str(), nullptr);
    std::ostringstream s;
    if (plausible) {
      s << v * std::uniform_real_distribution<double>(0.7, 1.3)(rng_);
    } else {
      const double factors[] = {0.0, -1.0, 10.0, 0.1, 1e6, 1e-6};
      const int k = pick(9);
      if (k < 6) {
        s << v * factors[k];
      } else {
        s << (k == 6 ? "nan" : k == 7 ? ".inf" : "1e309");
      }
    }
    line = line.substr(0, at) + s.str() + line.substr(end);
  }
  std::mt19937 rng_;
};

struct Outcome {
  int code{-1};
  std::vector<std::string> err;
};

Outcome run(const std::vector<std::string>& args, const fs::path& scratch,
            std::chrono::seconds timeout) {
  coflow::runtime::SpawnOptions o;
  o.output_path = (scratch / "stdout.txt").string();
  o.error_path = (scratch / "stderr.txt").string();
  coflow::runtime::ChildProcess c(coflow::testing::binary("tools/coflow"), args, o);
  Outcome r;
  if (!c.wait(std::chrono::duration_cast<std::chrono::milliseconds>(timeout))) {
    c.stop(1s);
    return r;  // a hang
  }
  r.code = WIFEXITED(c.status()) ? WEXITSTATUS(c.status()) : 128 + WTERMSIG(c.status());
  r.err = lines_of(slurp(scratch / "stderr.txt"));
  return r;
}

std::vector<std::string> bases() {
  std::vector<std::string> out;
  for (const char* n :
       {"single_obstacle", "multi_obstacle_k35", "multi_obstacle_k25", "experiment"}) {
    out.push_back(slurp(scenario_file(n)));
  }
  out.push_back(slurp(fs::path(COFLOW_SOURCE_DIR) / "tests/system/short_hop.yaml"));
  return out;
}

std::string describe(const Outcome& o, const std::string& text) {
  std::string s = "exit " + std::to_string(o.code) + ", stderr:\n";
  for (const auto& l : o.err) s += "  " + l.substr(0, 300) + "\n";
  return s + "file:\n" + text.substr(0, 3000);
}

// GIVEN hundreds of mutated scenario files WHEN each is planned THEN the exit status is 0, 2
// or 3, and an exit 2 says why in exactly one line.
TEST(ScenarioFuzz, PlanEndsWithZeroTwoOrThreeAndOneLineOnTwo) {
  const fs::path dir = out_dir("fuzz_plan");
  fs::create_directories(dir);
  const auto base = bases();
  Mutator m(20261215);
  int twos = 0, others = 0;
  std::map<std::string, int> reasons;  // the problem named, for the record
  for (int i = 0; i < 300; ++i) {
    const std::string text = m.mutate(base[static_cast<std::size_t>(i) % base.size()], false);
    const fs::path file = dir / "mutated.yaml";
    std::ofstream(file, std::ios::binary | std::ios::trunc) << text;
    fs::remove_all(dir / "out");
    const Outcome o =
        run({"plan", "--scenario", file.string(), "--out", (dir / "out").string(), "--no-plot"},
            dir, 60s);
    ASSERT_TRUE(o.code == 0 || o.code == 2 || o.code == 3)
        << "mutation " << i << ": " << describe(o, text);
    if (o.code == 2) {
      ++twos;
      ASSERT_EQ(o.err.size(), 1u) << "mutation " << i << ": " << describe(o, text);
      EXPECT_LE(o.err[0].size(), 1000u) << "mutation " << i;
      const auto key = o.err[0].rfind(": ", o.err[0].rfind(": ") - 1);
      ++reasons[o.err[0].substr(key == std::string::npos ? 0 : key, 40)];
    } else {
      ++others;
    }
  }
  RecordProperty("refused", twos);
  RecordProperty("planned", others);
  std::cout << "refused " << twos << ", planned " << others
            << "; kinds of refusal: " << reasons.size() << "\n";
  // The mutations are meant to break files: most must be refused, and not all.
  EXPECT_GT(twos, 150);
  EXPECT_LT(twos, 300);
  fs::remove_all(dir);
}

// GIVEN a sample of scenario files with their numbers changed WHEN each is flown in lockstep
// THEN the exit status is 0, 2 or 3 (one line on 2): what the check lets through flies.
TEST(ScenarioFuzz, RunEndsWithZeroTwoOrThreeAndOneLineOnTwo) {
  coflow::testing::ShmJanitor janitor;
  const fs::path dir = out_dir("fuzz_run");
  fs::create_directories(dir);
  const auto base = bases();
  Mutator m(4242);
  std::map<int, int> codes;
  for (int i = 0; i < 6; ++i) {
    // The short hop (index 4) and the single obstacle (0): the quickest flights.
    const std::string text = m.mutate(base[i % 2 == 0 ? 4 : 0], true);
    const fs::path file = dir / "mutated.yaml";
    std::ofstream(file, std::ios::binary | std::ios::trunc) << text;
    fs::remove_all(dir / "out");
    const Outcome o =
        run({"run", "--scenario", file.string(), "--out", (dir / "out").string(), "--quiet",
             "--domain", std::to_string(coflow::testing::test_domain_id()), "--topic-prefix",
             coflow::testing::unique_topic_prefix() + std::to_string(i) + "/"},
            dir, 240s);
    ASSERT_TRUE(o.code == 0 || o.code == 2 || o.code == 3)
        << "mutation " << i << ": " << describe(o, text);
    if (o.code == 2) {
      ASSERT_EQ(o.err.size(), 1u) << "mutation " << i << ": " << describe(o, text);
    }
    ++codes[o.code];
  }
  // Most of these files must fly (their numbers moved by at most 30 %).
  EXPECT_GE(codes[0] + codes[3], 3)
      << "flown " << codes[0] << ", not reached " << codes[3] << ", refused " << codes[2];
  std::cout << "flown " << codes[0] << ", not reached " << codes[3] << ", refused " << codes[2]
            << "\n";
  fs::remove_all(dir);
}

}  // namespace
