// Mutation sites of C++ sources, for tests/mutation/run_mutants.sh: one
// operator or constant changed at a time. Host tool, standard library only.
//
//   mutate sites FILE...               every site: file, index, line, what
//   mutate pick SEED COUNT FILE...     COUNT sites drawn without repeats by
//                                      a seeded xorshift64* (the same draw
//                                      on every machine), in draw order
//   mutate write FILE INDEX OUT        FILE with site INDEX applied, to OUT
//
// Sites are found outside comments, string and character literals and
// preprocessor lines: a binary operator written with a space on each side
// (the project's style; template brackets and unary minus have none), so
// `<` <-> `<=`, `>` <-> `>=`, `==` <-> `!=`, `&&` <-> `||`, `+` <-> `-`,
// `*` -> `/`; a `!` before an operand is dropped; `true` <-> `false`; a
// numeric literal n becomes (n + 1), or, with a fraction or an exponent,
// (2 * n) (a zero doubled is equivalent by construction: such mutants are
// listed in tests/mutation/equivalent.txt). Bad usage: a one-line error, exit 2.
#include <cctype>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct Site {
  std::size_t pos;      // byte offset of the replaced text
  std::size_t len;      // bytes replaced
  std::string with;     // replacement
  int line;
};

bool ident_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

// Marks the bytes that are code: not in a comment, literal or preprocessor line.
std::vector<bool> code_mask(const std::string& s) {
  std::vector<bool> code(s.size(), false);
  std::size_t i = 0;
  bool line_start = true;
  while (i < s.size()) {
    const char c = s[i];
    if (line_start && c == '#') {  // a preprocessor line (with continuations)
      while (i < s.size() && s[i] != '\n') i += (s[i] == '\\' && i + 1 < s.size()) ? 2 : 1;
      continue;
    }
    if (c == '\n') { line_start = true; ++i; continue; }
    if (c != ' ' && c != '\t') line_start = false;
    if (c == '/' && i + 1 < s.size() && s[i + 1] == '/') {
      while (i < s.size() && s[i] != '\n') ++i;
      continue;
    }
    if (c == '/' && i + 1 < s.size() && s[i + 1] == '*') {
      const std::size_t e = s.find("*/", i + 2);
      i = e == std::string::npos ? s.size() : e + 2;
      continue;
    }
    if (c == '"' || c == '\'') {
      // A digit separator (1'000) is not a literal.
      if (c == '\'' && i > 0 && std::isxdigit(static_cast<unsigned char>(s[i - 1]))) { code[i++] = true; continue; }
      ++i;
      while (i < s.size() && s[i] != c && s[i] != '\n') i += s[i] == '\\' ? 2 : 1;
      ++i;
      continue;
    }
    code[i++] = true;
  }
  return code;
}

std::vector<Site> find_sites(const std::string& s) {
  const std::vector<bool> code = code_mask(s);
  std::vector<Site> out;
  int line = 1;
  const auto at = [&](std::size_t i, const char* t) { return s.compare(i, std::char_traits<char>::length(t), t) == 0; };
  const auto spaced = [&](std::size_t i, std::size_t n) {
    return i > 0 && s[i - 1] == ' ' && i + n < s.size() && s[i + n] == ' ';
  };
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '\n') { ++line; continue; }
    if (!code[i]) continue;
    // Two-character operators first.
    static const char* const two[][2] = {{"<=", "<"}, {">=", ">"}, {"==", "!="}, {"!=", "=="},
                                         {"&&", "||"}, {"||", "&&"}};
    bool done = false;
    for (const auto& p : two)
      if (at(i, p[0]) && spaced(i, 2)) {
        out.push_back({i, 2, p[1], line});
        ++i;
        done = true;
        break;
      }
    if (done) continue;
    static const char* const one[][2] = {{"<", "<="}, {">", ">="}, {"+", "-"}, {"-", "+"}, {"*", "/"}};
    for (const auto& p : one)
      if (s[i] == p[0][0] && spaced(i, 1)) {
        out.push_back({i, 1, p[1], line});
        done = true;
        break;
      }
    if (done) continue;
    // Negation of an operand: "!x", "!(": dropped.
    if (s[i] == '!' && i + 1 < s.size() && s[i + 1] != '=' && (ident_char(s[i + 1]) || s[i + 1] == '(')) {
      out.push_back({i, 1, "", line});
      continue;
    }
    if (i > 0 && ident_char(s[i - 1])) continue;  // inside an identifier
    if (at(i, "true") && !ident_char(s[i + 4])) { out.push_back({i, 4, "false", line}); i += 3; continue; }
    if (at(i, "false") && !ident_char(s[i + 5])) { out.push_back({i, 5, "true", line}); i += 4; continue; }
    if (std::isdigit(static_cast<unsigned char>(s[i]))) {
      std::size_t e = i;
      bool real = false;
      const bool hex = at(i, "0x") || at(i, "0X");
      if (hex) e += 2;
      while (e < s.size() && (ident_char(s[e]) || s[e] == '.' || s[e] == '\'' ||
                              ((s[e] == '-' || s[e] == '+') && !hex && (s[e - 1] == 'e' || s[e - 1] == 'E')))) {
        if (!hex && (s[e] == '.' || s[e] == 'e' || s[e] == 'E')) real = true;
        ++e;
      }
      const std::string lit = s.substr(i, e - i);
      out.push_back({i, e - i, real ? "(2 * " + lit + ")" : "(" + lit + " + 1)", line});
      i = e - 1;
    }
  }
  return out;
}

bool read_file(const std::string& path, std::string& out) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return false;
  std::ostringstream ss;
  ss << f.rdbuf();
  out = ss.str();
  return true;
}

std::string describe(const std::string& s, const Site& t) {
  std::string from = s.substr(t.pos, t.len);
  return "line " + std::to_string(t.line) + ": '" + from + "' -> '" + t.with + "'";
}

int usage(const char* why) {
  std::fprintf(stderr, "mutate: %s (usage: mutate sites FILE... | pick SEED COUNT FILE... | write FILE INDEX OUT)\n", why);
  return 2;
}

bool to_u64(const char* a, std::uint64_t& v) {
  char* end = nullptr;
  v = std::strtoull(a, &end, 10);
  return a[0] != '\0' && *end == '\0' && a[0] != '-';
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) return usage("missing arguments");
  const std::string cmd = argv[1];
  if (cmd == "sites" || cmd == "pick") {
    std::uint64_t seed = 0, count = 0;
    int first = 2;
    if (cmd == "pick") {
      if (argc < 5 || !to_u64(argv[2], seed) || !to_u64(argv[3], count)) return usage("pick needs SEED COUNT FILE...");
      first = 4;
    }
    struct Entry { std::string file; std::size_t index; std::string what; };
    std::vector<Entry> all;
    for (int a = first; a < argc; ++a) {
      std::string s;
      if (!read_file(argv[a], s)) return usage((std::string("cannot read ") + argv[a]).c_str());
      const std::vector<Site> sites = find_sites(s);
      for (std::size_t k = 0; k < sites.size(); ++k) all.push_back({argv[a], k, describe(s, sites[k])});
    }
    if (cmd == "pick") {
      std::uint64_t x = seed * 0x9E3779B97F4A7C15ull + 1;
      const auto next = [&x] {
        x ^= x >> 12; x ^= x << 25; x ^= x >> 27;
        return x * 0x2545F4914F6CDD1Dull;
      };
      if (count > all.size()) count = all.size();
      for (std::size_t k = 0; k < count; ++k) {  // partial Fisher-Yates
        const std::size_t j = k + static_cast<std::size_t>(next() % (all.size() - k));
        std::swap(all[k], all[j]);
      }
      all.resize(count);
    }
    for (const Entry& e : all) std::printf("%s %zu %s\n", e.file.c_str(), e.index, e.what.c_str());
    return 0;
  }
  if (cmd == "write") {
    std::uint64_t index = 0;
    if (argc != 5 || !to_u64(argv[3], index)) return usage("write needs FILE INDEX OUT");
    std::string s;
    if (!read_file(argv[2], s)) return usage((std::string("cannot read ") + argv[2]).c_str());
    const std::vector<Site> sites = find_sites(s);
    if (index >= sites.size()) return usage("site index out of range");
    const Site& t = sites[index];
    const std::string m = s.substr(0, t.pos) + t.with + s.substr(t.pos + t.len);
    const std::string tmp = std::string(argv[4]) + ".tmp";
    {
      std::ofstream o(tmp, std::ios::binary);
      o << m;
      if (!o) return usage("cannot write the mutant");
    }
    if (std::rename(tmp.c_str(), argv[4]) != 0) return usage("cannot write the mutant");
    std::printf("%s\n", describe(s, t).c_str());
    return 0;
  }
  return usage("unknown command");
}
