#include "annotation/xml_parser.h"

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <mutex>
#include <new>
#include <xercesc/framework/MemBufInputSource.hpp>
#include <xercesc/sax/Locator.hpp>
#include <xercesc/sax/SAXParseException.hpp>
#include <xercesc/sax2/Attributes.hpp>
#include <xercesc/sax2/DefaultHandler.hpp>
#include <xercesc/sax2/SAX2XMLReader.hpp>
#include <xercesc/sax2/XMLReaderFactory.hpp>
#include <xercesc/util/OutOfMemoryException.hpp>
#include <xercesc/util/PlatformUtils.hpp>
#include <xercesc/util/SecurityManager.hpp>
#include <xercesc/util/XMLException.hpp>
#include <xercesc/util/XMLUni.hpp>

namespace mocapdb {

namespace xc = XERCES_CPP_NAMESPACE;

// Fills XmlAttributes from Xerces attributes (a friend of XmlAttributes).
class XmlAttributesBuilder {
 public:
  static XmlAttributes Make(const std::vector<std::pair<std::string, std::string>>* pairs,
                            size_t count) {
    XmlAttributes attributes;
    attributes.pairs_ = pairs;
    attributes.count_ = count;
    return attributes;
  }
};

namespace {

// Appends UTF-16 as UTF-8; an unpaired surrogate (which Xerces would have
// refused as a character) becomes U+FFFD.
void AppendUtf8(const XMLCh* text, size_t length, std::string* out) {
  for (size_t i = 0; i < length; ++i) {
    uint32_t c = text[i];
    if (c < 0x80) {
      out->push_back(static_cast<char>(c));
      continue;
    }
    if (c >= 0xD800 && c <= 0xDBFF && i + 1 < length && text[i + 1] >= 0xDC00 &&
        text[i + 1] <= 0xDFFF) {
      c = 0x10000 + ((c - 0xD800) << 10) + (text[i + 1] - 0xDC00);
      ++i;
    } else if (c >= 0xD800 && c <= 0xDFFF) {
      c = 0xFFFD;
    }
    if (c < 0x800) {
      out->push_back(static_cast<char>(0xC0 | (c >> 6)));
    } else if (c < 0x10000) {
      out->push_back(static_cast<char>(0xE0 | (c >> 12)));
      out->push_back(static_cast<char>(0x80 | ((c >> 6) & 0x3F)));
    } else {
      out->push_back(static_cast<char>(0xF0 | (c >> 18)));
      out->push_back(static_cast<char>(0x80 | ((c >> 12) & 0x3F)));
      out->push_back(static_cast<char>(0x80 | ((c >> 6) & 0x3F)));
    }
    out->push_back(static_cast<char>(0x80 | (c & 0x3F)));
  }
}

std::string Utf8(const XMLCh* text) {
  std::string out;
  if (text) AppendUtf8(text, std::char_traits<char16_t>::length(text), &out);
  return out;
}

Status InitializeXerces() {
  static std::once_flag once;
  static Status status;
  // Xerces is never terminated: every Xerces object must be gone before
  // Terminate, and other threads may be parsing at any time.
  std::call_once(once, [] {
    try {
      xc::XMLPlatformUtils::Initialize();
    } catch (const xc::XMLException& e) {
      status = Status::IOError("cannot initialize Xerces-C++: " + Utf8(e.getMessage()));
    }
  });
  return status;
}

// Thrown from a callback to stop the parse; the Status is kept in the bridge.
struct StopParsing {};

class SaxBridge : public xc::DefaultHandler {
 public:
  SaxBridge(std::string_view source, XmlHandler* handler, const XmlLimits& limits)
      : source_(source), handler_(handler), limits_(limits) {}

  const Status& status() const { return status_; }

  void setDocumentLocator(const xc::Locator* const locator) override { locator_ = locator; }

  void startElement(const XMLCh* const, const XMLCh* const, const XMLCh* const qname,
                    const xc::Attributes& attributes) override {
    if (++depth_ > limits_.max_depth) {
      Fail(Status::InvalidArgument("elements nested deeper than " +
                                   std::to_string(limits_.max_depth)));
    }
    text_bytes_ = 0;
    name_.clear();
    AppendUtf8(qname, std::char_traits<char16_t>::length(qname), &name_);
    const size_t count = attributes.getLength();
    if (pairs_.size() < count) pairs_.resize(count);
    for (size_t i = 0; i < count; ++i) {
      const XMLCh* value = attributes.getValue(i);
      const size_t length = std::char_traits<char16_t>::length(value);
      if (length > limits_.max_value_bytes) TooLong("attribute value");
      pairs_[i].first.clear();
      pairs_[i].second.clear();
      AppendUtf8(attributes.getQName(i), std::char_traits<char16_t>::length(attributes.getQName(i)),
                 &pairs_[i].first);
      AppendUtf8(value, length, &pairs_[i].second);
      if (pairs_[i].second.size() > limits_.max_value_bytes) TooLong("attribute value");
    }
    Check(handler_->StartElement(name_, XmlAttributesBuilder::Make(&pairs_, count)));
  }

  void endElement(const XMLCh* const, const XMLCh* const, const XMLCh* const qname) override {
    --depth_;
    text_bytes_ = 0;
    name_.clear();
    AppendUtf8(qname, std::char_traits<char16_t>::length(qname), &name_);
    Check(handler_->EndElement(name_));
  }

  void characters(const XMLCh* const chars, const XMLSize_t length) override {
    text_.clear();
    AppendUtf8(chars, length, &text_);
    text_bytes_ += text_.size();
    if (text_bytes_ > limits_.max_value_bytes) TooLong("text");
    Check(handler_->Text(text_));
  }

  xc::InputSource* resolveEntity(const XMLCh* const, const XMLCh* const) override {
    static const XMLByte kNothing[1] = {0};
    return new xc::MemBufInputSource(kNothing, 0, u"", false);
  }

  void externalEntityDecl(const XMLCh* const name, const XMLCh* const,
                          const XMLCh* const system_id) override {
    Fail(Status::InvalidArgument("external entity '" + Utf8(name) + "' (" + Utf8(system_id) +
                                 ") refused: annotation files need none"));
  }

  void error(const xc::SAXParseException& e) override { throw e; }
  void fatalError(const xc::SAXParseException& e) override { throw e; }

  std::string Where() const {
    if (!locator_) return std::string(source_);
    return std::string(source_) + ":" + std::to_string(locator_->getLineNumber()) + ":" +
           std::to_string(locator_->getColumnNumber());
  }

 private:
  [[noreturn]] void Fail(const Status& status) {
    status_ = Status::InvalidArgument(Where() + ": " + std::string(status.message()));
    throw StopParsing{};
  }
  void Check(const Status& status) {
    if (!status.ok()) Fail(status);
  }
  [[noreturn]] void TooLong(const char* what) {
    Fail(Status::InvalidArgument(std::string(what) + " longer than " +
                                 std::to_string(limits_.max_value_bytes) + " bytes"));
  }

  std::string_view source_;
  XmlHandler* handler_;
  const XmlLimits& limits_;
  const xc::Locator* locator_ = nullptr;
  Status status_;
  uint32_t depth_ = 0;
  size_t text_bytes_ = 0;
  std::string name_;
  std::string text_;
  std::vector<std::pair<std::string, std::string>> pairs_;
};

// True for a document whose declaration claims UTF-16 (or UCS-2) although
// its bytes are 8-bit: no BOM, "<?xml" in ASCII. Xerces would refuse it.
bool ClaimsUtf16ButIs8Bit(std::span<const char> bytes) {
  const std::string_view text(bytes.data(), bytes.size());
  if (!text.starts_with("<?xml")) return false;
  const size_t end = text.find("?>");
  if (end == std::string_view::npos) return false;
  std::string declaration(text.substr(0, end));
  for (char& c : declaration) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const size_t encoding = declaration.find("encoding");
  if (encoding == std::string::npos) return false;
  const size_t quote = declaration.find_first_of("\"'", encoding);
  if (quote == std::string::npos) return false;
  const std::string_view name = std::string_view(declaration).substr(quote + 1);
  return name.starts_with("utf-16") || name.starts_with("ucs-2") || name.starts_with("utf16");
}

void Configure(xc::SAX2XMLReader* reader, xc::SecurityManager* security, SaxBridge* bridge) {
  reader->setFeature(xc::XMLUni::fgSAX2CoreValidation, false);
  reader->setFeature(xc::XMLUni::fgSAX2CoreNameSpaces, false);
  reader->setFeature(xc::XMLUni::fgXercesSchema, false);
  reader->setFeature(xc::XMLUni::fgXercesLoadSchema, false);
  reader->setFeature(xc::XMLUni::fgXercesLoadExternalDTD, false);
  reader->setFeature(xc::XMLUni::fgXercesDisableDefaultEntityResolution, true);
  reader->setFeature(xc::XMLUni::fgXercesIdentityConstraintChecking, false);
  reader->setProperty(xc::XMLUni::fgXercesSecurityManager, security);
  reader->setContentHandler(bridge);
  reader->setErrorHandler(bridge);
  reader->setEntityResolver(bridge);
  reader->setDeclarationHandler(bridge);
}

}  // namespace

Status ParseXml(std::span<const char> bytes, std::string_view source_name, XmlHandler* handler,
                const XmlLimits& limits) {
  MOCAPDB_RETURN_IF_ERROR(InitializeXerces());
  // Declared before the reader, which keeps pointers to both: the reader is
  // destroyed first.
  xc::SecurityManager security;
  security.setEntityExpansionLimit(limits.max_entity_expansions);
  SaxBridge bridge(source_name, handler, limits);
  const std::string source(source_name);
  try {
    std::unique_ptr<xc::SAX2XMLReader> reader(xc::XMLReaderFactory::createXMLReader());
    Configure(reader.get(), &security, &bridge);
    xc::MemBufInputSource input(reinterpret_cast<const XMLByte*>(bytes.data()), bytes.size(),
                                u"document", false);
    if (ClaimsUtf16ButIs8Bit(bytes)) input.setEncoding(u"UTF-8");
    reader->parse(input);
  } catch (const StopParsing&) {
    return bridge.status();
  } catch (const xc::SAXParseException& e) {
    return Status::InvalidArgument(source + ":" + std::to_string(e.getLineNumber()) + ":" +
                                   std::to_string(e.getColumnNumber()) + ": " +
                                   Utf8(e.getMessage()));
  } catch (const xc::XMLException& e) {
    return Status::InvalidArgument(bridge.Where() + ": " + Utf8(e.getMessage()));
  } catch (const xc::SAXException& e) {
    return Status::InvalidArgument(bridge.Where() + ": " + Utf8(e.getMessage()));
  } catch (const xc::OutOfMemoryException&) {
    return Status::InvalidArgument(bridge.Where() + ": out of memory while parsing");
  } catch (const std::bad_alloc&) {
    return Status::InvalidArgument(bridge.Where() + ": out of memory while parsing");
  } catch (...) {
    return Status::InvalidArgument(bridge.Where() + ": unexpected error while parsing");
  }
  return Status::Ok();
}

}  // namespace mocapdb
