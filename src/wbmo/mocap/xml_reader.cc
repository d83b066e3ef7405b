#include "wbmo/mocap/xml_reader.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <mutex>

#include <libxml/parser.h>
#include <libxml/tree.h>
#include <libxml/xmlIO.h>
#include <libxml/xmlerror.h>
#include <libxml/xmlreader.h>

namespace wbmo::mocap {

struct XmlReader::Parser {
  // An error libxml2 reported, already in our words.
  struct Failure {
    int line = 0;
    std::string element;  // "<name>", "</name>" or empty
    std::string message;
    bool empty = false;  // no element at all: Next() gives kEof, the caller words it
  };

  std::FILE* in = nullptr;
  std::uintmax_t size = 0;  // bytes of the file
  bool read_failed = false;
  xmlTextReaderPtr reader = nullptr;
  bool failed = false;  // a fatal error was reported; `error` is the first one
  Failure error;
  bool has_recoverable = false;  // a non-fatal error, in case libxml2 stops on one
  Failure recoverable;

  ~Parser() {
    if (reader) xmlFreeTextReader(reader);
    if (in) std::fclose(in);
  }
};

namespace {

// No network, no DTD loading, no entity substitution (XML_PARSE_NOENT is not set), CDATA as
// text, line numbers beyond 65535 kept for text nodes.
constexpr int kParseOptions = XML_PARSE_NONET | XML_PARSE_NOCDATA | XML_PARSE_BIG_LINES;
constexpr unsigned kMaxShortLine = 65535;  // libxml2 keeps node lines in 16 bits

void Silent(void*, const char*, ...) {}

void InitLibxml2() {
  static std::once_flag once;
  std::call_once(once, [] { xmlInitParser(); });
  // Per thread: libxml2's generic error printer writes to stderr; ours report errors.
  xmlSetGenericErrorFunc(nullptr, Silent);
}

int ReadInput(void* context, char* buffer, int len) {
  auto* p = static_cast<XmlReader::Parser*>(context);
  const std::size_t n = std::fread(buffer, 1, static_cast<std::size_t>(len), p->in);
  if (n == 0 && std::ferror(p->in)) {
    p->read_failed = true;
    return -1;
  }
  return static_cast<int>(n);
}

std::string Str(const xmlChar* s) { return s ? reinterpret_cast<const char*>(s) : ""; }

// "prefix:name" of an element node.
std::string QualifiedName(const xmlNode* node) {
  std::string name = Str(node->name);
  if (node->ns && node->ns->prefix) name = Str(node->ns->prefix) + ":" + name;
  return name;
}

// libxml2's message on one line, without its trailing newline.
std::string OneLine(const char* message) {
  std::string out;
  for (const char* c = message ? message : ""; *c; ++c) out.push_back(*c == '\n' ? ' ' : *c);
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out.empty() ? "malformed XML" : out;
}

bool IsNameChar(unsigned char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-' || c == '.' || c == ':' || c >= 0x80;
}

// The attribute name before `name="` when the parser stopped at the value (libxml2 does not
// say which attribute it was parsing); empty if the text there does not look like that.
std::string AttributeBefore(const xmlParserCtxt* ctxt) {
  if (!ctxt || !ctxt->input || !ctxt->input->base || !ctxt->input->cur) return "";
  const xmlChar* begin = ctxt->input->base;
  const xmlChar* p = ctxt->input->cur;
  auto blank = [](xmlChar c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
  while (p > begin && blank(p[-1])) --p;
  if (p == begin || p[-1] != '=') return "";
  --p;
  while (p > begin && blank(p[-1])) --p;
  const xmlChar* end = p;
  while (p > begin && IsNameChar(p[-1]) && end - p < 256) --p;
  return std::string(reinterpret_cast<const char*>(p), static_cast<std::size_t>(end - p));
}

// The name of the start tag that the parser's position is in (an error in its attributes),
// or empty: the last '<' before the position starts a name, and no '>' outside quotes
// follows it (attribute values hold no '<').
std::string StartTagName(const xmlParserCtxt* ctxt) {
  if (!ctxt || !ctxt->input || !ctxt->input->base || !ctxt->input->cur) return "";
  const xmlChar* begin = ctxt->input->base;
  const xmlChar* cur = ctxt->input->cur;
  const xmlChar* name = cur;
  while (name > begin && name[-1] != '<' && cur - name < (1 << 16)) --name;
  if (name == begin || name[-1] != '<') return "";
  const xmlChar* p = name;
  while (p < cur && IsNameChar(*p)) ++p;
  if (p == name) return "";  // </, <!, <?
  const std::string tag(reinterpret_cast<const char*>(name), static_cast<std::size_t>(p - name));
  xmlChar quote = 0;
  for (; p < cur; ++p) {
    if (quote) {
      if (*p == quote) quote = 0;
    } else if (*p == '"' || *p == '\'') {
      quote = *p;
    } else if (*p == '>') {
      return "";  // that tag ended before the position
    }
  }
  return tag;
}

// Our words for libxml2's error `e`, using the parser's state at the error.
XmlReader::Parser::Failure Describe(const XmlReader::Parser& parser, const xmlError& e) {
  XmlReader::Parser::Failure d;
  d.line = e.line;
  d.message = OneLine(e.message);
  const xmlParserCtxt* ctxt =
      e.domain == XML_FROM_PARSER ? static_cast<const xmlParserCtxt*>(e.ctxt) : nullptr;
  // In an entity's text (a parser of its own, without the file name) libxml2 counts that
  // text's lines: take the document parser's line, where the entity is used.
  if (ctxt && parser.reader && (ctxt->inputNr > 1 || !ctxt->input || !ctxt->input->filename))
    d.line = xmlTextReaderGetParserLineNumber(parser.reader);
  // The innermost element open in the parser, and the line it was opened at (0 = unknown).
  std::string open;
  int open_line = 0;
  if (ctxt && ctxt->nameNr > 0) {
    const xmlNode* node = ctxt->node;
    if (node && node->type == XML_ELEMENT_NODE) {
      open = QualifiedName(node);
      if (node->line > 0 && node->line < kMaxShortLine) open_line = node->line;
    } else {
      open = Str(ctxt->name);
    }
  }
  const std::string opened_at = open_line > 0 ? fmt::format(" opened at line {}", open_line) : "";
  const std::string tag = StartTagName(ctxt);
  if (!tag.empty()) {
    d.element = "<" + tag + ">";
  } else if (!open.empty()) {
    d.element = "<" + open + ">";
  }

  switch (e.code) {
    case XML_ERR_DOCUMENT_EMPTY:
    case XML_ERR_DOCUMENT_END: {
      // At the end of the input: inside an element (truncated), after the root element, or
      // before any element.
      const xmlNode* root = ctxt && ctxt->myDoc ? xmlDocGetRootElement(ctxt->myDoc) : nullptr;
      if (!open.empty()) {
        d.message = fmt::format("file ends inside <{}>{} (truncated?)", open, opened_at);
      } else if (root) {
        d.element.clear();
        d.message =
            fmt::format("content after the end of the root element <{}>", QualifiedName(root));
      } else if (ctxt) {
        d.empty = true;
      }
      return d;
    }
    case XML_ERR_TAG_NAME_MISMATCH:  // str1 = open element, int1 = its line, str2 = end tag
      d.element = "</" + Str(reinterpret_cast<const xmlChar*>(e.str2)) + ">";
      d.message = e.int1 > 0 ? fmt::format("expected </{}> (opened at line {})",
                                           e.str1 ? e.str1 : "", e.int1)
                             : fmt::format("expected </{}>", e.str1 ? e.str1 : "");
      return d;
    case XML_ERR_ENTITY_LOOP:  // also libxml2's answer to an exponential expansion
      d.message = "entity expansion refused (a loop, or too large)";
      return d;
    case XML_ERR_UNSUPPORTED_ENCODING:
      d.message = fmt::format("unsupported encoding \"{}\" (declared in <?xml ... ?>)",
                              e.str1 ? e.str1 : "");
      return d;
    case XML_ERR_UNDECLARED_ENTITY:
      d.message = fmt::format("unknown entity '&{};'", e.str1 ? e.str1 : "");
      return d;
    case XML_ERR_ATTRIBUTE_NOT_STARTED: {
      const std::string attribute = AttributeBefore(ctxt);
      d.message = attribute.empty()
                      ? "attribute: expected a quoted value"
                      : fmt::format("attribute '{}': expected a quoted value", attribute);
      break;
    }
    default:
      if (d.message.rfind("Input is not proper UTF-8", 0) == 0) {
        std::string bytes = OneLine(e.str1);
        if (bytes.rfind("Bytes: ", 0) == 0) bytes = "bytes " + bytes.substr(7);
        d.message = fmt::format(
            "not valid UTF-8 ({}); a file in another encoding must declare it, e.g. <?xml "
            "version=\"1.0\" encoding=\"ISO-8859-1\"?>",
            bytes);
      }
      break;
  }
  // An error at the end of the file (a tag, comment or declaration cut off). The parser's
  // offset is the file's only when it converts nothing (UTF-8 or ASCII).
  const xmlParserInput* in = ctxt ? ctxt->input : nullptr;
  if (in && in->buf && !in->buf->encoder && in->base && in->cur && parser.size > 0 &&
      static_cast<std::uintmax_t>(in->consumed) + static_cast<std::uintmax_t>(in->cur - in->base) >=
          parser.size)
    d.message = "file ends early (truncated?): " + d.message;
  return d;
}

// Line of the first "<!DOCTYPE" in the file's first MB (libxml2 keeps no line for it), 0 if
// not found there (or the file is not in an ASCII-compatible encoding).
int DoctypeLine(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string text(1 << 20, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  const std::size_t at = text.find("<!DOCTYPE");
  if (at == std::string::npos) return 0;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
}

void OnError(void* context, xmlErrorPtr e) {
  auto* p = static_cast<XmlReader::Parser*>(context);
  if (!e) return;
  try {
    if (e->level < XML_ERR_FATAL) {
      // Warnings and recoverable errors (e.g. an undeclared namespace prefix) do not stop the
      // parse; the first is kept in case libxml2 gives up anyway.
      if (e->level == XML_ERR_ERROR && !p->has_recoverable) {
        p->has_recoverable = true;
        p->recoverable = Describe(*p, *e);
      }
      return;
    }
    if (!p->failed) {
      p->failed = true;
      p->error = Describe(*p, *e);
    }
  } catch (...) {  // out of memory while wording the error: still an error
    p->failed = true;
  }
}

}  // namespace

XmlReader::XmlReader(const std::filesystem::path& file)
    : file_(file), parser_(std::make_unique<Parser>()) {
  InitLibxml2();
  parser_->in = std::fopen(file.c_str(), "rb");
  if (!parser_->in) Fail({file.string(), 0, ""}, "cannot open file");
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  parser_->size = ec ? 0 : size;
  parser_->reader =
      xmlReaderForIO(ReadInput, nullptr, parser_.get(), file.c_str(), nullptr, kParseOptions);
  if (!parser_->reader) Fail({file.string(), 0, ""}, "cannot start the XML parser");
  xmlTextReaderSetStructuredErrorHandler(parser_->reader, OnError, parser_.get());
}

XmlReader::~XmlReader() = default;

void XmlReader::FailHere(const std::string& what) const {
  throw Error({file_.string(), line_, name_.empty() ? "" : "<" + name_ + ">"}, what);
}

void XmlReader::FailParse() {
  const Parser& p = *parser_;
  if (p.read_failed) Fail({file_.string(), line_, ""}, "read error");
  const Parser::Failure* e = p.failed ? &p.error : p.has_recoverable ? &p.recoverable : nullptr;
  if (!e) Fail({file_.string(), line_, ""}, "malformed XML (libxml2 stopped without a message)");
  throw Error({file_.string(), e->line > 0 ? e->line : line_, e->element}, e->message);
}

int XmlReader::Read() {
  const int rc = xmlTextReaderRead(parser_->reader);
  if (rc == 1) return xmlTextReaderNodeType(parser_->reader);
  if (parser_->failed && parser_->error.empty && !seen_element_) return 0;
  if (rc < 0 || parser_->failed || parser_->read_failed) FailParse();
  return 0;
}

void XmlReader::TrackTextLine() {
  const xmlNode* node = xmlTextReaderCurrentNode(parser_->reader);
  if (!node) return;
  long line = node->line;
  if (node->line == kMaxShortLine) line = reinterpret_cast<std::intptr_t>(node->psvi);
  if (line > line_) line_ = static_cast<int>(line);
}

int XmlReader::ElementLine() {
  const xmlNode* node = xmlTextReaderCurrentNode(parser_->reader);
  if (node && node->line > 0 && node->line < kMaxShortLine) line_ = node->line;
  return line_;
}

void XmlReader::ReadAttributes() {
  attrs_.clear();
  xmlTextReaderPtr r = parser_->reader;
  if (xmlTextReaderHasAttributes(r) != 1) return;
  while (xmlTextReaderMoveToNextAttribute(r) == 1)
    attrs_.emplace_back(Str(xmlTextReaderConstName(r)), Str(xmlTextReaderConstValue(r)));
  xmlTextReaderMoveToElement(r);
}

const std::string* XmlReader::Attribute(const std::string& key) const {
  for (const auto& kv : attrs_)
    if (kv.first == key) return &kv.second;
  return nullptr;
}

XmlReader::Token XmlReader::Next() {
  last_was_start_ = false;
  if (pending_end_) {
    pending_end_ = false;
    name_ = open_.back().first;
    open_.pop_back();
    return Token::kEnd;
  }
  xmlTextReaderPtr r = parser_->reader;
  for (;;) {
    switch (Read()) {
      case 0:
        if (!open_.empty())
          throw Error({file_.string(), line_, "<" + open_.back().first + ">"},
                      fmt::format("file ends inside <{}> opened at line {} (truncated?)",
                                  open_.back().first, open_.back().second));
        name_.clear();
        return Token::kEof;
      case XML_READER_TYPE_ELEMENT:
        name_ = Str(xmlTextReaderConstName(r));
        tag_line_ = ElementLine();
        ReadAttributes();
        open_.emplace_back(name_, tag_line_);
        pending_end_ = xmlTextReaderIsEmptyElement(r) == 1;
        seen_element_ = true;
        last_was_start_ = true;
        return Token::kStart;
      case XML_READER_TYPE_END_ELEMENT:
        name_ = Str(xmlTextReaderConstName(r));
        tag_line_ = line_;
        if (!open_.empty()) open_.pop_back();
        return Token::kEnd;
      case XML_READER_TYPE_TEXT:
      case XML_READER_TYPE_CDATA:
      case XML_READER_TYPE_WHITESPACE:
      case XML_READER_TYPE_SIGNIFICANT_WHITESPACE:
        TrackTextLine();
        break;
      case XML_READER_TYPE_ENTITY_REFERENCE:
        FailHere(fmt::format("unknown entity '&{};'", Str(xmlTextReaderConstName(r))));
      case XML_READER_TYPE_DOCUMENT_TYPE: {
        // The entities a document declares itself are not expanded; refuse them at once.
        const auto* dtd = reinterpret_cast<const xmlDtd*>(xmlTextReaderCurrentNode(r));
        if (dtd && (dtd->entities || dtd->pentities))
          throw Error({file_.string(), DoctypeLine(file_), "<!DOCTYPE>"},
                      "entity declarations are not supported");
        break;
      }
      default:  // comments, processing instructions
        break;
    }
  }
}

std::string XmlReader::ReadText() {
  if (!last_was_start_) FailHere("internal: ReadText() not right after a start tag");
  last_was_start_ = false;
  const std::string element = name_;
  const int start_line = tag_line_;
  std::string text;
  if (pending_end_) {  // <a/>
    Next();
    return text;
  }
  xmlTextReaderPtr r = parser_->reader;
  for (;;) {
    switch (Read()) {
      case 0:
        throw Error({file_.string(), line_, "<" + element + ">"},
                    fmt::format("file ends inside <{}> opened at line {} (truncated?)", element,
                                start_line));
      case XML_READER_TYPE_TEXT:
      case XML_READER_TYPE_CDATA:
      case XML_READER_TYPE_WHITESPACE:
      case XML_READER_TYPE_SIGNIFICANT_WHITESPACE:
        TrackTextLine();
        if (const xmlChar* value = xmlTextReaderConstValue(r))
          text += reinterpret_cast<const char*>(value);
        break;
      case XML_READER_TYPE_END_ELEMENT:
        name_ = element;
        tag_line_ = line_;
        open_.pop_back();
        return text;
      case XML_READER_TYPE_ELEMENT:
        throw Error({file_.string(), ElementLine(), "<" + element + ">"},
                    "expected text only, found a child element");
      case XML_READER_TYPE_ENTITY_REFERENCE:
        FailHere(fmt::format("unknown entity '&{};'", Str(xmlTextReaderConstName(r))));
      default:  // comments, processing instructions
        break;
    }
  }
}

void XmlReader::Skip() {
  if (!last_was_start_) FailHere("internal: Skip() not right after a start tag");
  last_was_start_ = false;
  if (pending_end_) {  // <a/>
    Next();
    return;
  }
  xmlTextReaderPtr r = parser_->reader;
  // Nodes inside are read but not kept; only text lines are tracked.
  int depth = 1;
  while (depth > 0) {
    switch (Read()) {
      case 0:
        FailHere("internal: end of file while skipping");
      case XML_READER_TYPE_ELEMENT:
        ElementLine();
        if (xmlTextReaderIsEmptyElement(r) != 1) ++depth;
        break;
      case XML_READER_TYPE_END_ELEMENT:
        --depth;
        break;
      case XML_READER_TYPE_TEXT:
      case XML_READER_TYPE_CDATA:
      case XML_READER_TYPE_WHITESPACE:
      case XML_READER_TYPE_SIGNIFICANT_WHITESPACE:
        TrackTextLine();
        break;
      case XML_READER_TYPE_ENTITY_REFERENCE:
        FailHere(fmt::format("unknown entity '&{};'", Str(xmlTextReaderConstName(r))));
      default:
        break;
    }
  }
  name_ = open_.back().first;
  tag_line_ = line_;
  open_.pop_back();
}

}  // namespace wbmo::mocap
