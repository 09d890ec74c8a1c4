// The inputs and outputs of every subcommand and the one rule between them (file_options.h).
#include "file_options.h"

#include "number_option.h"
#include "output_file.h"

#include <filesystem>
#include <map>
#include <memory>

namespace vepro::cli {
namespace {

struct NamedFile {
  std::shared_ptr<std::string> option;  // the option's name, known once CLI11 has it
  std::string* path;
  OutputFiles files;  // outputs only
  bool folder = false;
};

struct FileRoles {
  std::string command;
  std::vector<NamedFile> inputs, outputs;
};

std::map<const CLI::App*, FileRoles>& roles() {
  static std::map<const CLI::App*, FileRoles> all;
  return all;
}

std::map<CLI::App*, std::vector<std::function<void()>>>& checks() {
  static std::map<CLI::App*, std::vector<std::function<void()>>> all;
  return all;
}

bool given(const std::string& path) { return !path.empty() && !is_stdout(path); }

// Whether `inner` lies in the folder `outer` (either may not exist yet).
bool inside(const std::string& inner, const std::string& outer) {
  namespace fs = std::filesystem;
  std::error_code e1, e2;
  const fs::path a = fs::weakly_canonical(fs::absolute(inner), e1), b = fs::weakly_canonical(fs::absolute(outer), e2);
  if (e1 || e2) return false;
  auto ai = a.begin();
  for (auto bi = b.begin(); bi != b.end(); ++bi, ++ai)
    if (bi->empty()) break;  // a trailing separator
    else if (ai == a.end() || *ai != *bi) return false;
  return true;
}

std::vector<std::string> written(const NamedFile& out) {
  return out.files ? out.files(*out.path) : std::vector<std::string>{*out.path};
}

void check_roles(const FileRoles& r) {
  const NamedFile* on_stdout = nullptr;
  for (std::size_t k = 0; k < r.outputs.size(); ++k) {
    const NamedFile& out = r.outputs[k];
    const std::string& value = *out.path;
    if (is_stdout(value)) {
      if (on_stdout) refuse(r.command, *out.option, value, "and " + *on_stdout->option + " - would both write to standard output");
      on_stdout = &out;
    }
    if (!given(value)) continue;
    for (const NamedFile& in : r.inputs) {
      if (!given(*in.path)) continue;
      for (const std::string& file : written(out))
        if (same_file(file, *in.path)) refuse(r.command, *out.option, value, "would overwrite the input " + *in.path + " (" + *in.option + ")");
      if (out.folder && inside(*in.path, value))
        refuse(r.command, *out.option, value, "holds the input " + *in.path + " (" + *in.option + "): the folder is written whole, keep the input outside it");
    }
    for (std::size_t j = k + 1; j < r.outputs.size(); ++j) {
      const NamedFile& other = r.outputs[j];
      if (!given(*other.path)) continue;
      for (const std::string& a : written(out))
        for (const std::string& b : written(other))
          if (same_file(a, b) || (out.folder && inside(b, value)) || (other.folder && inside(a, *other.path)))
            refuse(r.command, *out.option, value, "and " + *other.option + ' ' + *other.path + " name the same file");
    }
  }
}

FileRoles& roles_of(CLI::App& sub) {
  auto [it, added] = roles().try_emplace(&sub);
  if (added) {
    it->second.command = command_path(sub);
    after_parse(sub, [&sub] { check_roles(roles()[&sub]); });
  }
  return it->second;
}

}  // namespace

void after_parse(CLI::App& sub, std::function<void()> check) {
  auto& list = checks()[&sub];
  if (list.empty())
    sub.parse_complete_callback([&sub] {
      for (const auto& c : checks()[&sub]) c();
    });
  list.push_back(std::move(check));
}

CLI::Option* add_input(CLI::App& sub, const std::string& names, std::string& path, const std::string& help) {
  auto name = std::make_shared<std::string>();
  auto* opt = sub.add_option(names, path, help);
  *name = opt->get_name();
  roles_of(sub).inputs.push_back({name, &path, {}, false});
  return opt;
}

CLI::Option* add_output(CLI::App& sub, const std::string& names, std::string& path, const std::string& help, OutputFiles files) {
  auto name = std::make_shared<std::string>();
  auto* opt = sub.add_option(names, path, help);
  *name = opt->get_name();
  roles_of(sub).outputs.push_back({name, &path, std::move(files), false});
  return opt;
}

CLI::Option* add_output_folder(CLI::App& sub, const std::string& names, std::string& path, const std::string& help) {
  auto name = std::make_shared<std::string>();
  auto* opt = sub.add_option(names, path, help);
  *name = opt->get_name();
  const std::string command = command_path(sub);
  after_parse(sub, [command, name, &path] {
    if (is_stdout(path)) refuse(command, *name, path, "a job is a folder, not standard output");
  });
  roles_of(sub).outputs.push_back({name, &path, {}, true});
  return opt;
}

void list_file_options(std::ostream& out) {
  std::map<std::string, const FileRoles*> sorted;
  for (const auto& [app, r] : roles()) sorted[r.command] = &r;
  for (const auto& [command, r] : sorted) {
    for (const NamedFile& in : r->inputs) out << "input\t" << command << '\t' << *in.option << '\n';
    for (const NamedFile& o : r->outputs) out << "output\t" << command << '\t' << *o.option << '\t' << (o.folder ? "folder" : "file") << '\n';
  }
}

}  // namespace vepro::cli
