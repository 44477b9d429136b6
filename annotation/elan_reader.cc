// The SAX pass over an EAF file: collects time slots, tiers, annotations and
// linguistic types into a RawDocument; elan_resolve.cc does the rest.
#include "annotation/elan_reader.h"

#include <charconv>

#include "annotation/elan_raw.h"
#include "base/input_file.h"

namespace mocapdb {
namespace {

using elan::kNone;
using elan::RawAnnotation;
using elan::RawDocument;

class ElanHandler : public XmlHandler {
 public:
  explicit ElanHandler(RawDocument* raw) : raw_(*raw) {}

  Status StartElement(std::string_view name, const XmlAttributes& attributes) override {
    if (name == "TIME_SLOT") return TimeSlot(attributes);
    if (name == "ALIGNABLE_ANNOTATION" || name == "REF_ANNOTATION") {
      return Annotation(name == "ALIGNABLE_ANNOTATION", attributes);
    }
    if (name == "ANNOTATION_VALUE") {
      if (!in_annotation_) return Status::InvalidArgument("ANNOTATION_VALUE outside an annotation");
      in_value_ = true;
      return Status::Ok();
    }
    if (name == "TIER") return Tier(attributes);
    if (name == "LINGUISTIC_TYPE") {
      const auto id = attributes.Find("LINGUISTIC_TYPE_ID");
      if (!id) return Status::InvalidArgument("LINGUISTIC_TYPE without LINGUISTIC_TYPE_ID");
      raw_.constraints[std::string(*id)] = std::string(attributes.Find("CONSTRAINTS").value_or(""));
      return Status::Ok();
    }
    if (name == "HEADER") {
      const auto units = attributes.Find("TIME_UNITS");
      if (units && *units != "milliseconds") {
        return Status::NotSupported("TIME_UNITS '" + std::string(*units) + "' (only milliseconds)");
      }
      return Status::Ok();
    }
    if (name == "ANNOTATION_DOCUMENT") {
      raw_.format =
          std::string(attributes.Find("FORMAT").value_or(attributes.Find("VERSION").value_or("")));
      if (!raw_.format.empty() && raw_.format[0] >= '4' && raw_.format[0] <= '9') {
        return Status::NotSupported("EAF format " + raw_.format + " (2.x to 3.x are read)");
      }
      seen_root_ = true;
      return Status::Ok();
    }
    if (!seen_root_) {
      return Status::InvalidArgument("not an ELAN file: root element <" + std::string(name) +
                                     ">, expected <ANNOTATION_DOCUMENT>");
    }
    return Status::Ok();
  }

  Status EndElement(std::string_view name) override {
    if (name == "ANNOTATION_VALUE") in_value_ = false;
    if (name == "ALIGNABLE_ANNOTATION" || name == "REF_ANNOTATION") in_annotation_ = false;
    if (name == "TIER") tier_ = kNone;
    return Status::Ok();
  }

  Status Text(std::string_view text) override {
    if (in_value_) raw_.annotations.back().value.append(text);
    return Status::Ok();
  }

 private:
  Status TimeSlot(const XmlAttributes& attributes) {
    const auto id = attributes.Find("TIME_SLOT_ID");
    if (!id) return Status::InvalidArgument("TIME_SLOT without TIME_SLOT_ID");
    std::optional<int64_t> us;
    if (const auto value = attributes.Find("TIME_VALUE")) {
      int64_t ms = 0;
      const auto [end, error] = std::from_chars(value->data(), value->data() + value->size(), ms);
      if (error != std::errc() || end != value->data() + value->size() || ms < 0 ||
          ms > INT64_MAX / 1000) {
        return Status::InvalidArgument("TIME_SLOT '" + std::string(*id) + "': TIME_VALUE '" +
                                       std::string(*value) + "' is not a time in ms");
      }
      us = ms * 1000;
    }
    const auto [it, inserted] =
        raw_.slot_ids.try_emplace(std::string(*id), static_cast<uint32_t>(raw_.slots.size()));
    if (!inserted)
      return Status::InvalidArgument("duplicate TIME_SLOT_ID '" + std::string(*id) + "'");
    raw_.slots.push_back(us);
    return Status::Ok();
  }

  Status Tier(const XmlAttributes& attributes) {
    const auto id = attributes.Find("TIER_ID");
    if (!id) return Status::InvalidArgument("TIER without TIER_ID");
    tier_ = static_cast<uint32_t>(raw_.tiers.size());
    if (!raw_.tier_ids.try_emplace(std::string(*id), tier_).second) {
      return Status::InvalidArgument("duplicate TIER_ID '" + std::string(*id) + "'");
    }
    raw_.tiers.push_back({std::string(*id), std::string(attributes.Find("PARENT_REF").value_or("")),
                          std::string(attributes.Find("LINGUISTIC_TYPE_REF").value_or(""))});
    return Status::Ok();
  }

  Result<uint32_t> Slot(const XmlAttributes& attributes, std::string_view which) {
    const auto id = attributes.Find(which);
    if (!id) return Status::InvalidArgument("ALIGNABLE_ANNOTATION without " + std::string(which));
    const auto it = raw_.slot_ids.find(std::string(*id));
    if (it == raw_.slot_ids.end()) {
      return Status::InvalidArgument(std::string(which) + " '" + std::string(*id) +
                                     "' names no TIME_SLOT");
    }
    return it->second;
  }

  Status Annotation(bool aligned, const XmlAttributes& attributes) {
    if (tier_ == kNone) return Status::InvalidArgument("annotation outside a TIER");
    RawAnnotation annotation;
    annotation.tier = tier_;
    annotation.aligned = aligned;
    annotation.id = std::string(attributes.Find("ANNOTATION_ID").value_or(""));
    if (annotation.id.empty()) return Status::InvalidArgument("annotation without ANNOTATION_ID");
    if (aligned) {
      MOCAPDB_ASSIGN_OR_RETURN(annotation.slot1, Slot(attributes, "TIME_SLOT_REF1"));
      MOCAPDB_ASSIGN_OR_RETURN(annotation.slot2, Slot(attributes, "TIME_SLOT_REF2"));
    } else {
      const auto ref = attributes.Find("ANNOTATION_REF");
      if (!ref) return Status::InvalidArgument("REF_ANNOTATION without ANNOTATION_REF");
      annotation.ref = std::string(*ref);
      annotation.previous = std::string(attributes.Find("PREVIOUS_ANNOTATION").value_or(""));
    }
    raw_.annotations.push_back(std::move(annotation));
    in_annotation_ = true;
    return Status::Ok();
  }

  RawDocument& raw_;
  uint32_t tier_ = kNone;
  bool in_annotation_ = false;
  bool in_value_ = false;
  bool seen_root_ = false;
};

}  // namespace

Result<ElanDocument> ReadElan(std::span<const char> bytes, std::string_view source_name,
                              const XmlLimits& limits) {
  RawDocument raw;
  ElanHandler handler(&raw);
  MOCAPDB_RETURN_IF_ERROR(ParseXml(bytes, source_name, &handler, limits));
  return elan::Resolve(std::move(raw), source_name);
}

Result<ElanDocument> ReadElanFile(const std::string& path, const XmlLimits& limits) {
  MOCAPDB_ASSIGN_OR_RETURN(const std::string bytes, ReadInputFile(path));
  return ReadElan(bytes, path, limits);
}

}  // namespace mocapdb
