#include "mocapdb/input_files.h"

#include <algorithm>
#include <map>
#include <string>

namespace mocapdb {
namespace {

namespace fs = std::filesystem;

std::string Lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

bool HasExtension(const fs::path& path, std::span<const std::string_view> extensions) {
  const std::string extension = Lower(path.extension().string());
  return std::find(extensions.begin(), extensions.end(), extension) != extensions.end();
}

std::string KindOf(fs::file_type type) {
  switch (type) {
    case fs::file_type::directory:
      return "a directory";
    case fs::file_type::block:
    case fs::file_type::character:
      return "a device";
    case fs::file_type::fifo:
      return "a FIFO";
    case fs::file_type::socket:
      return "a socket";
    default:
      return "not a regular file";
  }
}

// Why `path` (the target of a link when it is one) is not a readable regular
// file, or empty when it is one.
std::string WhyNotAFile(const fs::path& path) {
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (error) {
    std::error_code link_error;
    if (fs::is_symlink(fs::symlink_status(path, link_error))) {
      return "broken symbolic link (" + error.message() + ")";
    }
    return error.message();
  }
  if (status.type() != fs::file_type::regular) {
    return "not a regular file (" + KindOf(status.type()) + ")";
  }
  return {};
}

class Collector {
 public:
  Collector(std::span<const std::string_view> extensions, const KeyRule& rule)
      : extensions_(extensions), rule_(rule) {}

  void AddArgument(const std::string& argument) {
    std::error_code error;
    const fs::file_status status = fs::status(argument, error);
    if (!error && status.type() == fs::file_type::directory) {
      Walk(argument);
      return;
    }
    if (error && !fs::exists(fs::symlink_status(argument, error))) {
      Problem(argument, "no such file or directory");
      return;
    }
    if (std::string why = WhyNotAFile(argument); !why.empty()) {
      Problem(argument, why);
      return;
    }
    Add(argument, fs::path());
  }

  InputSet Take() { return std::move(set_); }

 private:
  // Depth first with an explicit stack; links to directories are not entered.
  void Walk(const fs::path& root) {
    std::vector<fs::path> pending{root};
    std::vector<fs::path> found;
    while (!pending.empty()) {
      const fs::path directory = std::move(pending.back());
      pending.pop_back();
      std::error_code error;
      fs::directory_iterator it(directory, error);
      if (error) {
        Problem(directory.string(), "cannot read directory (" + error.message() + ")");
        continue;
      }
      for (; !error && it != fs::directory_iterator(); it.increment(error)) {
        const fs::path& path = it->path();
        std::error_code entry_error;
        const fs::file_type type = it->symlink_status(entry_error).type();
        if (entry_error) {
          Problem(path.string(), entry_error.message());
        } else if (type == fs::file_type::directory) {
          pending.push_back(path);
        } else if (HasExtension(path, extensions_)) {
          if (std::string why = WhyNotAFile(path); !why.empty()) {
            Problem(path.string(), why);
          } else {
            found.push_back(path);
          }
        }
      }
      if (error) Problem(directory.string(), "cannot read directory (" + error.message() + ")");
    }
    std::sort(found.begin(), found.end());
    for (const fs::path& path : found) Add(path, root);
  }

  void Add(const fs::path& path, const fs::path& root) {
    std::error_code error;
    const uintmax_t size = fs::file_size(path, error);
    set_.files.push_back(InputFile{path, MotionKeyFor(path, root, rule_), error ? 0 : size});
  }

  void Problem(std::string path, std::string reason) {
    set_.problems.push_back(InputProblem{std::move(path), std::move(reason)});
  }

  std::span<const std::string_view> extensions_;
  const KeyRule& rule_;
  InputSet set_;
};

}  // namespace

InputSet CollectInputFiles(const std::vector<std::string>& arguments,
                           std::span<const std::string_view> extensions, const KeyRule& rule) {
  Collector collector(extensions, rule);
  for (const std::string& argument : arguments) {
    try {
      collector.AddArgument(argument);
    } catch (const std::exception& e) {  // only bad_alloc is left: no call here throws otherwise
      InputSet partial = collector.Take();
      partial.problems.push_back(InputProblem{argument, e.what()});
      return partial;
    }
  }
  return collector.Take();
}

std::vector<std::string> KeyCollisions(const std::vector<InputFile>& files) {
  std::map<std::string_view, const InputFile*> first;
  std::vector<std::string> collisions;
  for (const InputFile& file : files) {
    auto [it, inserted] = first.emplace(file.key, &file);
    if (!inserted) {
      collisions.push_back("key '" + file.key + "' of " + file.path.string() +
                           " is also the key of " + it->second->path.string());
    }
  }
  return collisions;
}

}  // namespace mocapdb
