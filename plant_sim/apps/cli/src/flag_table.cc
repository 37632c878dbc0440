#include "aquaservo/cli/flag_table.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "aquaservo/cli/numbers.h"
#include "aquaservo/cli/output.h"

namespace aquaservo::cli {

Flag Flag::needed() && {
  required = true;
  return std::move(*this);
}

Flag Flag::repeats() && {
  repeatable = true;
  return std::move(*this);
}

Flag Flag::defaults_to(std::string text) && {
  fallback = std::move(text);
  return std::move(*this);
}

Flag Flag::also(std::function<void()> after) && {
  Apply inner = std::move(apply);
  apply = [inner = std::move(inner), after = std::move(after)](const Flag& f, const std::string& v) {
    inner(f, v);
    after();
  };
  return std::move(*this);
}

std::string accepted(const Flag& f) { return f.unit.empty() ? f.accepts : f.accepts + " " + f.unit; }

void refuse(const Flag& f, const std::string& value) {
  throw UsageError(f.name + ": expected " + accepted(f) + ", got '" + value + "'");
}

namespace {

// The fields every factory sets; a numeric range, when given as text, also
// becomes the accepted-values text the help and the errors quote.
Flag entry(std::string name, std::string value, std::string unit, std::string fallback,
           std::string help, Kind kind, std::string lo = "", std::string hi = "") {
  Flag f;
  f.name = std::move(name);
  f.value = std::move(value);
  f.unit = std::move(unit);
  f.fallback = std::move(fallback);
  f.help = std::move(help);
  f.kind = kind;
  if (!lo.empty()) f.accepts = "[" + lo + ", " + hi + "]";
  f.lo = std::move(lo);
  f.hi = std::move(hi);
  return f;
}

Flag numeric(std::string name, std::string value, std::string unit, double lo, double hi,
             std::string fallback, std::string help, std::function<void(double)> store) {
  Flag f = entry(std::move(name), std::move(value), std::move(unit), std::move(fallback),
                 std::move(help), Kind::kNumber, shortest(lo), shortest(hi));
  // A bound that is a firmware float prints as the float ("0.01" for
  // 0.01f, cli::shortest); typed as printed it is that bound, so the
  // decimal is accepted and stored as the bound itself.
  const double lo_shown = decimal(f.lo).value_or(lo), hi_shown = decimal(f.hi).value_or(hi);
  f.apply = [lo, hi, lo_shown, hi_shown, store = std::move(store)](const Flag& self, const std::string& text) {
    const std::optional<double> v = decimal(text);
    if (!v || *v < std::fmin(lo, lo_shown) || *v > std::fmax(hi, hi_shown)) refuse(self, text);
    store(std::fmin(std::fmax(*v, lo), hi));
  };
  return f;
}

}  // namespace

Flag number(std::string name, std::string value, std::string unit, double& target, double lo,
            double hi, std::string help) {
  return numeric(std::move(name), std::move(value), std::move(unit), lo, hi, shortest(target),
                 std::move(help), [&target](double v) { target = v; });
}

Flag number(std::string name, std::string value, std::string unit, float& target, double lo,
            double hi, std::string help) {
  return numeric(std::move(name), std::move(value), std::move(unit), lo, hi, shortest(target),
                 std::move(help), [&target](double v) { target = static_cast<float>(v); });
}

Flag integer_flag(std::string name, std::string value, std::string unit, std::int64_t lo,
                  std::int64_t hi, std::string fallback, std::string help,
                  std::function<void(std::int64_t)> store) {
  Flag f = entry(std::move(name), std::move(value), std::move(unit), std::move(fallback),
                 std::move(help), Kind::kInteger, std::to_string(lo), std::to_string(hi));
  f.apply = [lo, hi, store = std::move(store)](const Flag& self, const std::string& text) {
    const std::optional<std::int64_t> v = decimal_int(text);
    if (!v || *v < lo || *v > hi) refuse(self, text);
    store(*v);
  };
  return f;
}

Flag integer(std::string name, std::string value, std::string unit, std::uint64_t& target,
             std::uint64_t lo, std::uint64_t hi, std::string help) {
  Flag f = entry(std::move(name), std::move(value), std::move(unit), std::to_string(target),
                 std::move(help), Kind::kInteger, std::to_string(lo), std::to_string(hi));
  f.apply = [lo, hi, &target](const Flag& self, const std::string& text) {
    const std::optional<std::uint64_t> v = decimal_uint(text);
    if (!v || *v < lo || *v > hi) refuse(self, text);
    target = *v;
  };
  return f;
}

Flag choice_flag(std::string name, std::vector<std::string> names, int current, std::string help,
                 std::function<void(int)> store) {
  Flag f;
  f.name = std::move(name);
  for (std::size_t i = 0; i < names.size(); ++i) f.accepts += (i ? "|" : "") + names[i];
  f.value = f.accepts;
  f.fallback = current >= 0 && current < static_cast<int>(names.size()) ? names[current] : "";
  f.choices = std::move(names);
  f.help = std::move(help);
  f.kind = Kind::kChoice;
  f.apply = [store = std::move(store)](const Flag& self, const std::string& text) {
    for (std::size_t i = 0; i < self.choices.size(); ++i)
      if (self.choices[i] == text) return store(static_cast<int>(i));
    throw UsageError(self.name + ": expected one of " + self.accepts + ", got '" + text + "'");
  };
  return f;
}

Flag option(std::string name, bool& target, std::string help) {
  Flag f;
  f.name = std::move(name);
  f.fallback = target ? "on" : "off";
  f.accepts = "no value";
  f.help = std::move(help);
  f.kind = Kind::kSwitch;
  f.apply = [&target](const Flag&, const std::string&) { target = true; };
  return f;
}

Flag text(std::string name, std::string value, std::string& target, std::string accepts,
          std::string help, Check check) {
  Flag f;
  f.name = std::move(name);
  f.value = std::move(value);
  f.fallback = target.empty() ? "none" : target;
  f.accepts = std::move(accepts);
  f.help = std::move(help);
  f.kind = Kind::kText;
  f.apply = [&target, check = std::move(check)](const Flag& self, const std::string& v) {
    if (v.empty()) refuse(self, v);
    if (v[0] == '-')
      throw UsageError(self.name + ": '" + v + "' looks like a flag, not a value "
                       "(write ./" + v + " for a path of that name)");
    if (check) check(self, v);
    target = v;
  };
  return f;
}

Flag output(std::string name, std::string& target, std::string help, StdoutUse use) {
  Flag f;
  f.name = std::move(name);
  f.value = "FILE";
  f.fallback = "none";
  f.accepts = use == kStdoutAllowed ? "a file name, or - for standard output" : "a file name";
  f.help = std::move(help);
  f.kind = Kind::kOutput;
  f.apply = [&target, use](const Flag& self, const std::string& v) {
    if (v == "-" && use == kFileOnly)
      throw UsageError(self.name + ": cannot write to standard output ('-'); give a file name");
    if (v.size() > 1 && v[0] == '-')
      throw UsageError(self.name + ": '" + v + "' looks like a flag, not a file name "
                       "(write ./" + v + " for a file of that name)");
    require_creatable(self.name, v);
    target = v;
  };
  return f;
}

std::string help_text(const Command& c) {
  std::string s = "usage: " + c.usage;
  for (const Flag& f : c.flags)
    if (f.required) s += " " + f.name + (f.value.empty() ? "" : " " + f.value);
  s += " [flags]";
  if (c.operands.into != nullptr) s += " " + c.operands.value;
  s += "\n  " + c.summary + "\n\n";
  if (c.operands.into != nullptr) {
    std::string head = "  " + c.operands.value;
    if (head.size() < 28) head.resize(28, ' ');
    s += head + c.operands.help + "\n\n";
  }
  s += "flags:\n";
  for (const Flag& f : c.flags) {
    std::string head = "  " + f.name + (f.value.empty() ? "" : " " + f.value);
    if (head.size() < 28) head.resize(28, ' ');
    else head += "\n" + std::string(28, ' ');
    s += head + f.help + "\n" + std::string(28, ' ');
    if (f.kind != Kind::kChoice && f.kind != Kind::kSwitch) s += accepted(f) + "; ";
    s += f.required ? std::string("required") : "default " + f.fallback;
    s += "\n";
  }
  s += "  --help, -h                print this help and exit 0\n";
  if (!c.notes.empty()) s += "\n" + c.notes + (c.notes.back() == '\n' ? "" : "\n");
  return s;
}

namespace {

const Flag* find(const Command& c, const std::string& name) {
  for (const Flag& f : c.flags)
    if (f.name == name) return &f;
  return nullptr;
}

// Two output flags naming the same file would overwrite one another.
void refuse_shared_outputs(const std::map<std::string, std::string>& outputs) {
  for (auto a = outputs.begin(); a != outputs.end(); ++a)
    for (auto b = std::next(a); b != outputs.end(); ++b) {
      bool same = a->second == b->second;
      if (!same && a->second != "-" && b->second != "-") {
        std::error_code e1, e2;
        const auto pa = std::filesystem::weakly_canonical(a->second, e1);
        const auto pb = std::filesystem::weakly_canonical(b->second, e2);
        same = !e1 && !e2 && pa == pb;
      }
      if (same)
        throw UsageError(a->first + " and " + b->first + " name the same " +
                         (a->second == "-" ? std::string("standard output") : "file '" + a->second + "'") +
                         " (one would overwrite the other)");
    }
}

}  // namespace

bool parse(const Command& c, int argc, char** argv, int first) {
  std::vector<bool> seen(c.flags.size(), false);
  std::map<std::string, std::string> outputs;
  for (int i = first; i < argc; ++i) {
    const std::string word = argv[i];
    if (word == "--help" || word == "-h") {
      std::fputs(help_text(c).c_str(), stdout);
      return false;
    }
    if (c.operands.into != nullptr && word.compare(0, 1, "-") != 0) {
      c.operands.into->push_back(word);
      continue;
    }
    if (word.size() < 3 || word.compare(0, 2, "--") != 0)
      throw UsageError("unexpected argument '" + word + "' (flags start with --; `" + c.usage +
                       " --help` lists them)");
    const Flag* f = find(c, word);
    if (f == nullptr)
      throw UsageError("unknown flag '" + word + "' (`" + c.usage + " --help` lists the flags)");
    const std::size_t index = static_cast<std::size_t>(f - c.flags.data());
    if (seen[index] && !f->repeatable) throw UsageError(word + ": given more than once");
    seen[index] = true;
    std::string value;
    if (!f->value.empty()) {
      if (i + 1 >= argc) throw UsageError(word + ": missing value (" + accepted(*f) + ")");
      value = argv[++i];
    }
    f->apply(*f, value);
    if (f->kind == Kind::kOutput) outputs[f->name] = value;
  }
  for (std::size_t i = 0; i < c.flags.size(); ++i)
    if (c.flags[i].required && !seen[i])
      throw UsageError(c.flags[i].name + " " + c.flags[i].value + " is required");
  if (c.operands.into != nullptr && c.operands.into->size() < c.operands.min)
    throw UsageError("expected at least " + std::to_string(c.operands.min) + " " + c.operands.value +
                     " (`" + c.usage + " --help`)");
  refuse_shared_outputs(outputs);
  return true;
}

}  // namespace aquaservo::cli
