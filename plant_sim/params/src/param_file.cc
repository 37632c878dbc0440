#include "aquaservo/plant_sim/param_file.h"

#include <optional>
#include <sstream>
#include <vector>

#include "aquaservo/cli/numbers.h"
#include "aquaservo/plant_sim/input_file.h"
#include "aquaservo/params/field_table.h"
#include "aquaservo/params/validate.h"

namespace aquaservo::plant_sim {

using params::Field;
using params::kFieldCount;
using params::kFields;
using params::Kind;

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

// Text -> value in the field's encoding; false when it is not a value of
// that kind at all (range is checked by the shared code afterwards).
bool parse_value(const Field& f, const std::string& text, double& out) {
  if (f.kind == Kind::kChoice) {
    for (std::uint8_t i = 0; i < f.choices.count; ++i)
      if (text == f.choices.names[i]) {
        out = i;
        return true;
      }
    return false;
  }
  if (f.auto_ok && text == "auto") {
    out = params::kAuto;
    return true;
  }
  // A sign may be written +1; every other number is a plain decimal.
  const std::string t = f.kind == Kind::kSign && text.size() > 1 && text[0] == '+' ? text.substr(1) : text;
  const std::optional<double> v = cli::decimal(t);
  if (!v || (f.auto_ok && *v == params::kAuto)) return false;  // auto only as "auto"

  out = *v;
  return true;
}

}  // namespace

std::string accepted_range(std::size_t i) {
  const Field& f = kFields[i];
  switch (f.kind) {
    case Kind::kChoice: {
      std::string s;
      for (std::uint8_t c = 0; c < f.choices.count; ++c) {
        if (c) s += '|';
        s += f.choices.names[c];
      }
      return s;
    }
    case Kind::kSign: return "-1 or +1";
    case Kind::kReal: break;
  }
  std::string s = cli::shortest(f.min) + " to " + cli::shortest(f.max);
  if (std::string(f.unit) != "-") s += std::string(" ") + f.unit;
  if (f.auto_ok) s += ", or auto";
  return s;
}

std::string format_value(const params::ParamSet& p, std::size_t i) {
  const Field& f = kFields[i];
  const double v = params::get(p, f);
  switch (f.kind) {
    case Kind::kChoice: return f.choices.names[static_cast<std::size_t>(v)];
    case Kind::kSign: return v > 0 ? "+1" : "-1";
    case Kind::kReal: break;
  }
  if (f.auto_ok && v == params::kAuto) return "auto";
  return cli::shortest(v);
}

ParamFileResult parse_param_text(const std::string& text, const std::string& name) {
  ParamFileResult r;
  r.params = params::kDefaults;
  std::vector<int> set_on_line(kFieldCount, 0);
  std::istringstream in(text);
  std::string raw;
  int line_no = 0;
  const auto fail = [&](int line, const std::string& msg) {
    r.ok = false;
    r.error = name + ":" + std::to_string(line) + ": " + msg;
    return r;
  };
  while (std::getline(in, raw)) {
    ++line_no;
    const auto hash = raw.find('#');
    const std::string line = trim(hash == std::string::npos ? raw : raw.substr(0, hash));
    if (line.empty()) continue;
    const auto eq = line.find('=');
    if (eq == std::string::npos)
      return fail(line_no, "expected 'key = value', got '" + line + "'");
    const std::string key = trim(line.substr(0, eq));
    const std::string value = trim(line.substr(eq + 1));
    const std::size_t i = params::find_field(key.c_str());
    if (i == kFieldCount)
      return fail(line_no, "unknown key '" + key + "' (aquasim params lists every key)");
    if (set_on_line[i] != 0)
      return fail(line_no, "duplicate key '" + key + "' (first set on line " +
                               std::to_string(set_on_line[i]) + ")");
    set_on_line[i] = line_no;
    double v = 0.0;
    const bool parsed = parse_value(kFields[i], value, v);
    const params::ParamCode code =
        parsed ? params::check_value(kFields[i], v) : params::ParamCode::kNotANumber;
    if (code != params::ParamCode::kOk)
      return fail(line_no, key + " = '" + value + "': " +
                               (parsed ? params::describe(code) : "not a value of this key") +
                               "; accepted: " + accepted_range(i));
    params::set(r.params, kFields[i], v);
  }
  const params::ParamError e = params::validate(r.params);
  if (!e.ok()) {
    const int line = set_on_line[e.field];
    r.ok = false;
    r.error = name;
    if (line != 0) {
      r.error += ':';
      r.error += std::to_string(line);
    }
    r.error += std::string(": ") + kFields[e.field].key + ": " + params::describe(e.code);
    return r;
  }
  r.ok = true;
  return r;
}

ParamFileResult read_param_file(const std::string& path) {
  // A parameter file is a few kB; 1 MiB bounds a wrong path's read.
  std::string text, why;
  if (!read_text_file(path, text, why, std::size_t{1} << 20)) {
    ParamFileResult r;
    r.error = why + " (expected a parameter file)";
    return r;
  }
  return parse_param_text(text, path);
}

std::string format_param_file(const params::ParamSet& p) {
  std::string s =
      "# aquaservo axis parameters: key = value, one per line; '#' starts a comment.\n"
      "# Keys not given keep their defaults. Units are in the key names.\n";
  std::string section;
  for (std::size_t i = 0; i < kFieldCount; ++i) {
    const Field& f = kFields[i];
    const std::string key = f.key;
    const std::string sec = key.substr(0, key.find('.'));
    if (sec != section) {
      s += "\n";
      section = sec;
    }
    s += "# " + std::string(f.help) + "; " + accepted_range(i) + "; default " +
         format_value(params::kDefaults, i) + "\n";
    s += key + " = " + format_value(p, i) + "\n";
  }
  return s;
}

std::string param_reference_markdown() {
  std::string s = "| key | unit | accepted | default | meaning |\n|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < kFieldCount; ++i) {
    const Field& f = kFields[i];
    s += "| `" + std::string(f.key) + "` | " + f.unit + " | " + accepted_range(i) + " | " +
         format_value(params::kDefaults, i) + " | " + f.help + " |\n";
  }
  return s;
}

}  // namespace aquaservo::plant_sim
