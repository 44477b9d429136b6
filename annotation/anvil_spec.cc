#include "annotation/anvil_spec.h"

#include <algorithm>
#include <system_error>

#include "base/input_file.h"

namespace mocapdb::anvil {
namespace {

class SpecHandler : public XmlHandler {
 public:
  explicit SpecHandler(Spec* spec) : spec_(*spec) {}

  Status StartElement(std::string_view name, const XmlAttributes& attributes) override {
    if (depth_++ == 0 && name != "annotation-spec") {
      return Status::InvalidArgument("not an ANVIL specification: root element <" +
                                     std::string(name) + ">, expected <annotation-spec>");
    }
    if (name == "group") {
      groups_.push_back(std::string(attributes.Find("name").value_or("")));
      return Status::Ok();
    }
    if (name == "track-spec") {
      const auto track = attributes.Find("name");
      if (!track) return Status::InvalidArgument("track-spec without name");
      std::string full;
      for (const std::string& group : groups_) full += group + ".";
      full += *track;
      TrackSpec& spec = spec_[full];
      spec.type = std::string(attributes.Find("type").value_or("primary"));
      spec.ref = std::string(attributes.Find("ref").value_or(""));
      current_ = &spec;
      return Status::Ok();
    }
    if (name == "attribute" && current_) {
      const auto attribute = attributes.Find("name");
      if (!attribute) return Status::InvalidArgument("attribute without name");
      auto& names = current_->attributes;
      if (std::find(names.begin(), names.end(), *attribute) == names.end()) {
        names.emplace_back(*attribute);
      }
    }
    return Status::Ok();
  }

  Status EndElement(std::string_view name) override {
    --depth_;
    if (name == "group" && !groups_.empty()) groups_.pop_back();
    if (name == "track-spec") current_ = nullptr;
    return Status::Ok();
  }

  Status Text(std::string_view) override { return Status::Ok(); }

 private:
  Spec& spec_;
  std::vector<std::string> groups_;
  TrackSpec* current_ = nullptr;
  int depth_ = 0;
};

bool IsFile(const std::filesystem::path& path) {
  std::error_code error;
  return std::filesystem::is_regular_file(path, error);
}

}  // namespace

Result<Spec> ReadSpecFile(const std::filesystem::path& path, const XmlLimits& limits) {
  MOCAPDB_ASSIGN_OR_RETURN(const std::string bytes, ReadInputFile(path.string()));
  Spec spec;
  SpecHandler handler(&spec);
  MOCAPDB_RETURN_IF_ERROR(ParseXml(bytes, path.string(), &handler, limits));
  return spec;
}

Result<std::filesystem::path> FindSpec(std::string_view src, const std::filesystem::path& folder) {
  if (src.empty()) return Status::NotFound("the <specification> has no src");
  const std::filesystem::path as_written(src);
  const std::filesystem::path candidate =
      as_written.is_absolute() ? as_written : folder / as_written;
  if (IsFile(candidate)) return candidate;
  const size_t slash = src.find_last_of("/\\");
  const std::string_view file_name = slash == std::string_view::npos ? src : src.substr(slash + 1);
  const std::filesystem::path beside = folder / std::filesystem::path(file_name);
  if (!file_name.empty() && IsFile(beside)) return beside;
  return Status::NotFound("specification '" + std::string(src) + "' not found (tried " +
                          candidate.string() + " and " + beside.string() + ")");
}

}  // namespace mocapdb::anvil
