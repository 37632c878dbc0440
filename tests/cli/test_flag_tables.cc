// Every command's flag table against its own help and its own validation:
// each flag appears in the help with its accepted range, unit and default;
// the range the help states is exactly the one apply() enforces (both ends
// accepted, the nearest values outside refused with a message quoting the
// help's range); malformed numbers are refused; --help is recognised only
// at a flag position.
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "aquaservo/cli/cli.h"
#include "check.h"
#include "aquabench/commands.h"
#include "aquasim/commands.h"
#include "aquasim/run_options.h"
#include "aquasim/virtual_axis_options.h"

namespace cli = aquaservo::cli;

namespace {

// Message of the UsageError apply() raises for value, or "" if accepted.
std::string refusal(const cli::Flag& f, const std::string& value) {
  try {
    f.apply(f, value);
  } catch (const cli::UsageError& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// Integer text plus delta (the ends of a 64-bit range step outside it).
std::string step_int(const std::string& text, int delta) {
  __extension__ __int128 v = 0;
  const bool neg = text[0] == '-';
  for (std::size_t i = neg ? 1 : 0; i < text.size(); ++i) v = v * 10 + (text[i] - '0');
  if (neg) v = -v;
  v += delta;
  const bool out_neg = v < 0;
  if (out_neg) v = -v;
  std::string s;
  do {
    s.insert(s.begin(), static_cast<char>('0' + static_cast<int>(v % 10)));
    v /= 10;
  } while (v != 0);
  return out_neg ? "-" + s : s;
}

void refused_naming_range(const cli::Flag& f, const std::string& value) {
  const std::string why = refusal(f, value);
  const bool ok = !why.empty() && contains(why, f.name) && contains(why, cli::accepted(f));
  if (!ok)
    std::fprintf(stderr, "%s '%s': refusal '%s' does not quote '%s'\n", f.name.c_str(),
                 value.c_str(), why.c_str(), cli::accepted(f).c_str());
  CHECK(ok);
}

void accepted_value(const cli::Flag& f, const std::string& value) {
  const std::string why = refusal(f, value);
  if (!why.empty()) std::fprintf(stderr, "%s '%s' refused: %s\n", f.name.c_str(), value.c_str(), why.c_str());
  CHECK(why.empty());
}

void check_command(const cli::Command& c) {
  const std::string help = cli::help_text(c);
  CHECK(contains(help, "usage: " + c.usage));
  CHECK(contains(help, "--help, -h"));
  for (std::size_t i = 0; i < c.flags.size(); ++i) {
    const cli::Flag& f = c.flags[i];
    CHECK(f.name.size() > 2 && f.name.compare(0, 2, "--") == 0);
    for (std::size_t j = i + 1; j < c.flags.size(); ++j) CHECK(c.flags[j].name != f.name);
    CHECK(!f.help.empty() && f.apply);
    // The flag's block in the help: its name and value name, help line,
    // accepted values with unit, and the default (or "required").
    const std::size_t at = help.find("\n  " + f.name + (f.value.empty() ? "" : " " + f.value));
    CHECK(at != std::string::npos);
    if (at == std::string::npos) {
      std::fprintf(stderr, "%s: %s missing from help\n", c.usage.c_str(), f.name.c_str());
      continue;
    }
    const std::size_t end = help.find("\n  --", at + 1);
    const std::string block = help.substr(at, end == std::string::npos ? std::string::npos : end - at);
    CHECK(contains(block, f.help));
    CHECK(contains(block, f.required ? std::string("required") : "default " + f.fallback));
    if (f.kind != cli::Kind::kSwitch) CHECK(contains(block, f.kind == cli::Kind::kChoice ? f.accepts : cli::accepted(f)));

    switch (f.kind) {
      case cli::Kind::kNumber: {
        CHECK(f.accepts == "[" + f.lo + ", " + f.hi + "]");
        accepted_value(f, f.lo);
        accepted_value(f, f.hi);
        const double lo = std::stod(f.lo), hi = std::stod(f.hi);
        accepted_value(f, cli::shortest(0.5 * (lo + hi)));
        refused_naming_range(f, cli::shortest(lo - std::fmax(std::fabs(lo), 1.0) * 1e-6));
        refused_naming_range(f, cli::shortest(hi + std::fmax(std::fabs(hi), 1.0) * 1e-6));
        for (const char* bad : {"", " 1", "1 ", "\t1", "+1", "0x10", "inf", "nan", "1e", "1,5", "abc", "--x"})
          refused_naming_range(f, bad);
        break;
      }
      case cli::Kind::kInteger: {
        CHECK(contains(f.accepts, "[") && contains(f.accepts, f.hi + "]"));
        accepted_value(f, f.lo);
        accepted_value(f, f.hi);
        refused_naming_range(f, step_int(f.lo, -1));
        refused_naming_range(f, step_int(f.hi, +1));
        for (const char* bad : {"", " 1", " -1", "1 ", "+1", "0x10", "1e3", "1.0", "2.5", "abc"})
          refused_naming_range(f, bad);
        break;
      }
      case cli::Kind::kChoice:
        CHECK(!f.choices.empty());
        for (const std::string& w : f.choices) accepted_value(f, w);
        refused_naming_range(f, "no-such-choice");
        refused_naming_range(f, f.choices[0] + " ");
        break;
      case cli::Kind::kOutput:
        // A forgotten value must not turn into a file named like a flag.
        CHECK(!refusal(f, "-h").empty());
        CHECK(!refusal(f, "--help").empty());
        CHECK(!refusal(f, "").empty());
        break;
      case cli::Kind::kSwitch:
        CHECK(f.value.empty());
        break;
      case cli::Kind::kText:
        CHECK(!refusal(f, "").empty());
        CHECK(!refusal(f, "--help").empty());
        break;
    }
  }
}

// parse(): --help only at a flag position; unknown flags refused.
void check_parse() {
  aquaservo::aquasim::RunOptions o;
  const cli::Command c = aquaservo::aquasim::run_command(o);
  auto run = [&](std::vector<std::string> words, std::string& error) {
    std::vector<char*> argv;
    for (std::string& w : words) argv.push_back(w.data());
    try {
      return cli::parse(c, static_cast<int>(argv.size()), argv.data()) ? 1 : 0;
    } catch (const cli::UsageError& e) {
      error = e.what();
      return -1;
    }
  };
  std::string e;
  CHECK(run({"run", "--scenario", "long", "--kp", "1000"}, e) == 1);
  CHECK(o.params.resolve().design_kp_v_per_m == 1000.0);  // --kp is a parameter-set field flag
  CHECK(run({"run", "--scenario", "short", "--help"}, e) == 0);
  CHECK(run({"run", "-h", "--bogus"}, e) == 0);
  CHECK(run({"run", "--scenario", "short", "--csv", "--help"}, e) == -1 && contains(e, "--csv"));
  CHECK(run({"run", "--scenario", "short", "--bogus"}, e) == -1 && contains(e, "unknown flag '--bogus'"));
  CHECK(run({"run", "--scenario", "short", "--kp", "1", "--kp", "2"}, e) == -1 && contains(e, "more than once"));
  // A setpoint source is required: checked after the table, with the
  // whole line known (--scenario, --target, --sine or --trajectory).
  const auto run_full = [](std::vector<std::string> words, std::string& error) {
    std::vector<char*> argv;
    for (std::string& w : words) argv.push_back(w.data());
    aquaservo::aquasim::RunOptions opts;
    try {
      return aquaservo::aquasim::parse_run_options(static_cast<int>(argv.size()), argv.data(), opts) ? 1 : 0;
    } catch (const cli::UsageError& ex) {
      error = ex.what();
      return -1;
    }
  };
  // No setpoint flag: the short step (the --scenario flag's default).
  aquaservo::aquasim::RunOptions none;
  char run_word[] = "run";
  char* no_source[] = {run_word};
  CHECK(aquaservo::aquasim::parse_run_options(1, no_source, none) &&
        none.spec.setpoint.kind == aquaservo::plant_sim::SetpointKind::kScenario &&
        none.spec.scenario == aquaservo::plant_sim::Scenario::kShort);
  CHECK(run_full({"run", "--scenario", "short", "--target", "0.3"}, e) == -1 && contains(e, "at most one"));
  CHECK(run_full({"run", "--scenario", "short", "--then", "0.1:0.3"}, e) == -1 && contains(e, "--then"));
  CHECK(run_full({"run", "--target", "0.3", "--then", "0.2:0.3", "--then", "0.1:0.2"}, e) == -1 &&
        contains(e, "increasing"));
  CHECK(run_full({"run", "--target", "0.3", "--profile", "step", "--max-jerk", "100"}, e) == -1 &&
        contains(e, "--max-jerk"));
  CHECK(run_full({"run", "--sine", "0.3:1"}, e) == -1 && contains(e, "--sine"));
  CHECK(run_full({"run", "--start", "0.45", "--sine", "0.1:1"}, e) == -1 && contains(e, "stroke"));
  CHECK(run_full({"run", "--start", "0.25", "--target", "0.3", "--then", "0.3:0.26"}, e) == 1);
  CHECK(run({"run", "--scenario", "short", "--csv", "-", "--svg", "-"}, e) == -1 && contains(e, "--svg"));
  CHECK(run({"run", "--scenario", "short", "stray"}, e) == -1 && contains(e, "stray"));
}

}  // namespace

int main() {
  {
    aquaservo::aquasim::RunOptions o;
    check_command(aquaservo::aquasim::run_command(o));
    aquaservo::aquasim::DesignOptions d;
    check_command(aquaservo::aquasim::design_command(d));
    aquaservo::aquasim::PaperOptions p;
    check_command(aquaservo::aquasim::paper_command(p));
    aquaservo::aquasim::ParamsOptions q;
    check_command(aquaservo::aquasim::params_command(q));
    aquaservo::aquasim::FaultsOptions fo;
    check_command(aquaservo::aquasim::faults_command(fo));
    aquaservo::aquasim::PlotOptions l;
    check_command(aquaservo::aquasim::plot_command(l));
    aquaservo::aquasim::IdentifyRunOptions ir;
    check_command(aquaservo::aquasim::identify_run_command(ir));
    aquaservo::aquasim::IdentifyOptions id;
    check_command(aquaservo::aquasim::identify_command(id));
    aquaservo::aquasim::BoardOptions bo;
    check_command(aquaservo::aquasim::board_command(bo));
    aquaservo::aquasim::VirtualAxisOptions va;
    check_command(aquaservo::aquasim::virtual_axis_command(va));
  }
  {
    aquaservo::aquabench::JitterOptions j;
    check_command(aquaservo::aquabench::jitter_command(j));
    aquaservo::aquabench::StepOptions s;
    check_command(aquaservo::aquabench::step_command(s));
    aquaservo::aquabench::SimOptions m;
    check_command(aquaservo::aquabench::sim_command(m));
    aquaservo::aquabench::TargetOptions t;
    check_command(aquaservo::aquabench::target_command(t));
    aquaservo::aquabench::MonteCarloOptions mc;
    check_command(aquaservo::aquabench::montecarlo_command(mc));
  }
  check_parse();
  return aquaservo::test::finish("test_flag_tables");
}
