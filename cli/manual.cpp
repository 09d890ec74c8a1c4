// vepro(1) and the shell completions written from CLI11's command table, so they can never list an option the binary lacks.
#include "manual.h"

#include "vepro_version.h"  // generated at build time (cmake/version.cmake)

#include <cstdint>
#include <cstdio>
#include <functional>
#include <set>
#include <vector>

namespace vepro::cli {

std::string version_text() { return std::string("vepro ") + kVeproVersion + " (commit " + kVeproCommit + ")"; }

namespace {

// One option as the generators need it: its spellings, its value's name and whether it takes one.
struct OptionRow {
  std::vector<std::string> names;  // -o, --output
  std::string value;               // FOLDER, mm|inch; empty for a flag
  std::string help, default_value;
  std::vector<std::string> choices;  // a choice option's words (its value name is their `|` list)
};

struct CommandRow {
  std::string path;  // "pocket", "dy10 encode"
  std::string description;
  std::vector<std::string> positionals;  // their names, in order
  std::vector<std::string> positional_help;
  std::vector<OptionRow> options;
  std::vector<std::string> subcommands;  // dy10: encode decode info
};

std::vector<std::string> split_bar(const std::string& text) {
  std::vector<std::string> parts;
  if (text.find('|') == std::string::npos) return parts;
  std::size_t from = 0;
  for (std::size_t at; (at = text.find('|', from)) != std::string::npos; from = at + 1) parts.push_back(text.substr(from, at - from));
  parts.push_back(text.substr(from));
  for (const std::string& p : parts)  // a value name such as [FILE|-] is no list of words
    if (p.empty() || p.find_first_of(" []<>") != std::string::npos) return {};
  return parts;
}

CommandRow row_of(const CLI::App& sub, const std::string& path) {
  CommandRow c;
  c.path = path;
  c.description = sub.get_description();
  for (const CLI::Option* opt : sub.get_options()) {
    if (opt->get_positional() && opt->get_lnames().empty() && opt->get_snames().empty()) {
      c.positionals.push_back(opt->get_name(true));
      c.positional_help.push_back(opt->get_description());
      continue;
    }
    OptionRow o;
    for (const std::string& s : opt->get_snames()) o.names.push_back("-" + s);
    for (const std::string& l : opt->get_lnames()) o.names.push_back("--" + l);
    if (opt->get_expected_max() != 0) o.value = opt->get_type_name().empty() ? "VALUE" : opt->get_type_name();
    o.help = opt->get_description();
    o.default_value = opt->get_default_str();
    o.choices = split_bar(o.value);
    c.options.push_back(o);
  }
  for (const CLI::App* s : sub.get_subcommands([](const CLI::App*) { return true; })) c.subcommands.push_back(s->get_name());
  return c;
}

// Every command of the table, depth first: "", then "asm", ..., "dy10", "dy10 encode", ...
std::vector<CommandRow> table(const CLI::App& app) {
  std::vector<CommandRow> rows;
  std::function<void(const CLI::App&, const std::string&)> walk = [&](const CLI::App& sub, const std::string& path) {
    rows.push_back(row_of(sub, path));
    for (const CLI::App* s : sub.get_subcommands([](const CLI::App*) { return true; }))
      walk(*s, path.empty() ? s->get_name() : path + " " + s->get_name());
  };
  walk(app, "");
  return rows;
}

// roff text: backslashes as \e, hyphens as \- (so man keeps them ASCII for copy and search), a leading . or ' guarded.
// Characters beyond ASCII (Δ, µ, ²) as \[uXXXX], which every troff reads whatever its input encoding.
std::string roff(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto ch = static_cast<unsigned char>(text[i]);
    if (ch >= 0x80) {
      const int extra = ch >= 0xF0 ? 3 : ch >= 0xE0 ? 2 : ch >= 0xC0 ? 1 : 0;
      std::uint32_t code = extra == 0 ? 0xFFFD : ch & (0x3F >> extra);
      for (int k = 0; k < extra && i + 1 < text.size(); ++k) code = code << 6 | (static_cast<unsigned char>(text[++i]) & 0x3F);
      char escape[16];
      std::snprintf(escape, sizeof escape, "\\[u%04X]", static_cast<unsigned>(code));
      out += escape;
    } else if (ch == '\\') out += "\\e";
    else if (ch == '-') out += "\\-";
    else if (ch == '\n') out += "\n.br\n";
    else out += static_cast<char>(ch);
  }
  if (!out.empty() && (out[0] == '.' || out[0] == '\'')) out.insert(0, "\\&");
  return out;
}

std::string joined(const std::vector<std::string>& words, const std::string& between) {
  std::string s;
  for (const std::string& w : words) s += (s.empty() ? "" : between) + w;
  return s;
}

// A single-quoted shell word.
std::string shell_word(const std::string& text) {
  std::string out = "'";
  for (char ch : text) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

// The help's first clause, for zsh's one-line descriptions: up to the first ';' or ':' (and no brackets, which zsh reads).
std::string short_help(const std::string& help) {
  std::string s = help.substr(0, help.find_first_of(";:"));
  for (char& ch : s)
    if (ch == '[' || ch == ']') ch = ch == '[' ? '(' : ')';
  if (s.size() > 90) s = s.substr(0, 87) + "...";
  return s;
}

}  // namespace

void write_man_page(const CLI::App& app, std::ostream& out) {
  const std::vector<CommandRow> rows = table(app);
  out << ".\\\" vepro(1): generated by `vepro --man` from the command table; edit the commands' help texts, not this file.\n"
      << ".TH VEPRO 1 \"\" \"" << roff(version_text()) << "\" \"User Commands\"\n"
      << ".SH NAME\nvepro \\- " << roff(app.get_description().substr(app.get_description().find(':') + 2)) << "\n"
      << ".SH SYNOPSIS\n.B vepro\n.I command\n[\\fIoptions\\fR] [\\fIinputs\\fR]\n.br\n.B vepro \\-\\-version\n.br\n"
      << ".B vepro\n.I command\n.B \\-\\-help\n"
      << ".SH DESCRIPTION\nOne binary, one subcommand per tool. Each subcommand below lists its inputs and options as "
         "\\fBvepro \\fIcommand\\fB \\-\\-help\\fR prints them, with their ranges.\n"
      << ".SH COMMANDS\n";
  for (const CommandRow& c : rows) {
    if (c.path.empty() || !c.subcommands.empty()) {
      if (!c.path.empty()) out << ".SS \"vepro " << roff(c.path) << "\"\n" << roff(c.description) << "\n.RS\nSubcommands: "
                               << roff(joined(c.subcommands, ", ")) << ".\n.RE\n";
      continue;
    }
    out << ".SS \"vepro " << roff(c.path) << "\"\n" << roff(c.description) << "\n.RS\n";
    for (std::size_t i = 0; i < c.positionals.size(); ++i)
      out << ".TP\n.I " << roff(c.positionals[i]) << "\n" << roff(c.positional_help[i]) << "\n";
    for (const OptionRow& o : c.options) {
      out << ".TP\n.B " << roff(joined(o.names, ", "));
      if (!o.value.empty()) out << " \\fI" << roff(o.value) << "\\fR";
      out << "\n" << roff(o.help);
      if (!o.default_value.empty()) out << " (default " << roff(o.default_value) << ")";
      out << "\n";
    }
    out << ".RE\n";
  }
  out << ".SH EXIT STATUS\n"
         ".TP\n0\nsuccess\n.TP\n1\nunreadable or invalid input (the message names the file, line and why)\n"
         ".TP\n2\nbad command line\n.TP\n3\nthe VM faulted\n.TP\n4\nthe step limit was reached before END\n"
         ".TP\n5\nkernels wait on each other forever\n.TP\n70\na bug in vepro: please report it\n"
         ".TP\n130, 143\ninterrupted by SIGINT or SIGTERM\n"
      << ".SH FILES\n.TP\n.I vepro.toml\nthe tool library and machine defaults, looked for in the job's folder, then in "
         "\\fI~/.config/vepro/\\fR\n"
      << ".SH SEE ALSO\nThe reference pages installed with it, \\fI/usr/share/doc/vepro/docs/reference/cli.md\\fR and the "
         "pages it links.\n";
}

void write_bash_completion(const CLI::App& app, std::ostream& out) {
  const std::vector<CommandRow> rows = table(app);
  out << "# bash completion for vepro: generated by `vepro --completion bash` from the command table.\n"
      << "_vepro() {\n"
      << "  local cur=${COMP_WORDS[COMP_CWORD]} prev=${COMP_WORDS[COMP_CWORD-1]} path=\"\" i w\n"
      << "  # The command path: the words before the cursor that are subcommands (vepro dy10 encode).\n"
      << "  for ((i = 1; i < COMP_CWORD; i++)); do\n"
      << "    w=${COMP_WORDS[i]}\n"
      << "    case \"${path:+$path }$w\" in\n";
  std::set<std::string> paths;
  for (const CommandRow& c : rows)
    if (!c.path.empty()) paths.insert(c.path);
  for (const std::string& p : paths) out << "      " << shell_word(p) << ") path=\"${path:+$path }$w\" ;;\n";
  out << "    esac\n  done\n"
      << "  local words=\"\" choices=\"\"\n"
      << "  case \"$path\" in\n";
  for (const CommandRow& c : rows) {
    out << "    " << (c.path.empty() ? "\"\"" : shell_word(c.path)) << ")\n";
    std::vector<std::string> names;
    for (const OptionRow& o : c.options) names.insert(names.end(), o.names.begin(), o.names.end());
    if (c.path.empty()) names.push_back("--version");
    out << "      case \"$prev\" in\n";
    for (const OptionRow& o : c.options)
      if (!o.choices.empty()) out << "        " << joined(o.names, "|") << ") choices=" << shell_word(joined(o.choices, " ")) << " ;;\n";
    out << "      esac\n";
    out << "      if [[ $cur == -* ]]; then words=" << shell_word(joined(names, " ")) << "; else words="
        << shell_word(joined(c.subcommands, " ")) << "; fi\n      ;;\n";
  }
  out << "  esac\n"
      << "  if [ -n \"$choices\" ]; then COMPREPLY=($(compgen -W \"$choices\" -- \"$cur\")); return; fi\n"
      << "  if [ -n \"$words\" ]; then COMPREPLY=($(compgen -W \"$words\" -- \"$cur\")); return; fi\n"
      << "  COMPREPLY=($(compgen -f -- \"$cur\"))\n"
      << "}\n"
      << "complete -o filenames -o bashdefault -F _vepro vepro\n";
}

void write_zsh_completion(const CLI::App& app, std::ostream& out) {
  const std::vector<CommandRow> rows = table(app);
  out << "#compdef vepro\n# zsh completion for vepro: generated by `vepro --completion zsh` from the command table.\n"
      << "_vepro() {\n  local -a path_words\n  local i w p=\"\"\n"
      << "  for ((i = 2; i < CURRENT; i++)); do\n    w=${words[i]}\n    case \"${p:+$p }$w\" in\n";
  for (const CommandRow& c : rows)
    if (!c.path.empty()) out << "      " << shell_word(c.path) << ") p=\"${p:+$p }$w\" ;;\n";
  out << "    esac\n  done\n  case \"$p\" in\n";
  for (const CommandRow& c : rows) {
    out << "    " << (c.path.empty() ? "\"\"" : shell_word(c.path)) << ")\n";
    if (!c.subcommands.empty()) {
      out << "      local -a subs=(";
      for (const CommandRow& s : rows) {
        const std::string prefix = c.path.empty() ? "" : c.path + " ";
        if (s.path.size() > prefix.size() && s.path.compare(0, prefix.size(), prefix) == 0 &&
            s.path.find(' ', prefix.size()) == std::string::npos)
          out << ' ' << shell_word(s.path.substr(prefix.size()) + ":" + short_help(s.description));
      }
      out << " )\n      _describe command subs\n      ;;\n";
      continue;
    }
    out << "      _arguments -s";
    for (const OptionRow& o : c.options) {
      std::string spec = o.names.size() > 1 ? "(" + joined(o.names, " ") + ")" : "";
      spec += o.names.size() > 1 ? "{" + joined(o.names, ",") + "}" : o.names.front();
      std::string tail = "[" + short_help(o.help) + "]";
      if (!o.value.empty())
        tail += ":" + (o.choices.empty() ? o.value : "value") + ":" + (o.choices.empty() ? "_files" : "(" + joined(o.choices, " ") + ")");
      // {a,b} is brace expansion in zsh, so the spellings stay outside the quotes.
      out << " \\\n        " << (o.names.size() > 1 ? shell_word(spec.substr(0, spec.find('{'))) + spec.substr(spec.find('{')) : shell_word(spec))
          << shell_word(tail);
    }
    out << " \\\n        '*:file:_files'\n      ;;\n";
  }
  out << "  esac\n}\n_vepro \"$@\"\n";
}

}  // namespace vepro::cli
