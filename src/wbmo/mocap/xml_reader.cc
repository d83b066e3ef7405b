#include "wbmo/mocap/xml_reader.h"

#include <cstring>

namespace wbmo::mocap {
namespace {

constexpr std::size_t kBufferSize = 1 << 20;

bool IsSpace(int c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
bool IsNameChar(int c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-' || c == '.' || c == ':' || c >= 0x80;
}

void AppendUtf8(unsigned code, std::string* out) {
  if (code < 0x80) {
    out->push_back(static_cast<char>(code));
  } else if (code < 0x800) {
    out->push_back(static_cast<char>(0xC0 | (code >> 6)));
    out->push_back(static_cast<char>(0x80 | (code & 0x3F)));
  } else if (code < 0x10000) {
    out->push_back(static_cast<char>(0xE0 | (code >> 12)));
    out->push_back(static_cast<char>(0x80 | ((code >> 6) & 0x3F)));
    out->push_back(static_cast<char>(0x80 | (code & 0x3F)));
  } else {
    out->push_back(static_cast<char>(0xF0 | (code >> 18)));
    out->push_back(static_cast<char>(0x80 | ((code >> 12) & 0x3F)));
    out->push_back(static_cast<char>(0x80 | ((code >> 6) & 0x3F)));
    out->push_back(static_cast<char>(0x80 | (code & 0x3F)));
  }
}

}  // namespace

XmlReader::XmlReader(const std::filesystem::path& file)
    : file_(file), in_(file, std::ios::binary), buf_(kBufferSize) {
  if (!in_) Fail({file.string(), 0, ""}, "cannot open file");
}

bool XmlReader::Fill() {
  if (pos_ < len_) return true;
  if (!in_) return false;
  in_.read(buf_.data(), static_cast<std::streamsize>(buf_.size()));
  len_ = static_cast<std::size_t>(in_.gcount());
  pos_ = 0;
  return len_ > 0;
}

int XmlReader::Get() {
  if (pos_ >= len_ && !Fill()) return -1;
  const int c = static_cast<unsigned char>(buf_[pos_++]);
  if (c == '\n') ++line_;
  return c;
}

int XmlReader::Peek() {
  if (pos_ >= len_ && !Fill()) return -1;
  return static_cast<unsigned char>(buf_[pos_]);
}

void XmlReader::FailHere(const std::string& what) const {
  throw Error({file_.string(), line_, name_.empty() ? "" : "<" + name_ + ">"}, what);
}

void XmlReader::SkipSpaces() {
  while (IsSpace(Peek())) Get();
}

std::string XmlReader::ReadName() {
  std::string n;
  while (IsNameChar(Peek())) n.push_back(static_cast<char>(Get()));
  if (n.empty()) {
    const int c = Peek();
    FailHere(c < 0 ? "file ends inside a tag (truncated?)"
                   : fmt::format("expected a name, found '{}'", static_cast<char>(c)));
  }
  return n;
}

void XmlReader::Expect(const char* literal, const char* what) {
  for (const char* p = literal; *p; ++p) {
    const int c = Get();
    if (c < 0) FailHere(fmt::format("file ends inside {} (truncated?)", what));
    if (c != *p) FailHere(fmt::format("malformed {}: expected '{}'", what, literal));
  }
}

void XmlReader::SkipUntil(const char* terminator, const char* what) {
  const std::size_t n = std::strlen(terminator);
  std::size_t matched = 0;
  while (matched < n) {
    const int c = Get();
    if (c < 0) FailHere(fmt::format("file ends inside {} (truncated?)", what));
    if (c == terminator[matched]) {
      ++matched;
    } else {
      matched = (c == terminator[0]) ? 1 : 0;
    }
  }
}

void XmlReader::DecodeEntity(std::string* out) {
  // Called after '&'.
  std::string ent;
  for (;;) {
    const int c = Get();
    if (c < 0) FailHere("file ends inside an entity reference (truncated?)");
    if (c == ';') break;
    if (ent.size() > 10) FailHere("malformed entity reference '&" + ent + "'");
    ent.push_back(static_cast<char>(c));
  }
  if (ent == "lt") {
    out->push_back('<');
  } else if (ent == "gt") {
    out->push_back('>');
  } else if (ent == "amp") {
    out->push_back('&');
  } else if (ent == "quot") {
    out->push_back('"');
  } else if (ent == "apos") {
    out->push_back('\'');
  } else if (ent.size() > 1 && ent[0] == '#') {
    const bool hex = ent[1] == 'x' || ent[1] == 'X';
    const std::string digits = ent.substr(hex ? 2 : 1);
    char* end = nullptr;
    const unsigned long code = std::strtoul(digits.c_str(), &end, hex ? 16 : 10);
    if (digits.empty() || *end != '\0' || code > 0x10FFFF)
      FailHere("malformed character reference '&" + ent + ";'");
    AppendUtf8(static_cast<unsigned>(code), out);
  } else {
    FailHere("unknown entity '&" + ent + ";'");
  }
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
  for (;;) {
    // Text outside ReadText() is skipped, but its entities must still be defined.
    int c = Get();
    std::string ignored;
    while (c >= 0 && c != '<') {
      if (c == '&') {
        DecodeEntity(&ignored);
        ignored.clear();
      }
      c = Get();
    }
    if (c < 0) {
      if (!open_.empty())
        throw Error({file_.string(), line_, "<" + open_.back().first + ">"},
                    fmt::format("file ends inside <{}> opened at line {} (truncated?)",
                                open_.back().first, open_.back().second));
      name_.clear();
      return Token::kEof;
    }
    tag_line_ = line_;
    c = Peek();
    if (c == '?') {
      SkipUntil("?>", "a processing instruction");
      continue;
    }
    if (c == '!') {
      Get();
      if (Peek() == '-') {
        Expect("--", "a comment");
        SkipUntil("-->", "a comment");
      } else if (Peek() == '[') {
        Expect("[CDATA[", "a CDATA section");
        SkipUntil("]]>", "a CDATA section");
      } else {
        SkipUntil(">", "a declaration");
      }
      continue;
    }
    if (c == '/') {
      Get();
      name_ = ReadName();
      SkipSpaces();
      Expect(">", "an end tag");
      if (open_.empty()) FailHere(fmt::format("end tag </{}> without a start tag", name_));
      if (open_.back().first != name_)
        throw Error({file_.string(), tag_line_, "</" + name_ + ">"},
                    fmt::format("expected </{}> (opened at line {})", open_.back().first,
                                open_.back().second));
      open_.pop_back();
      return Token::kEnd;
    }
    name_ = ReadName();
    attrs_.clear();
    for (;;) {
      SkipSpaces();
      c = Peek();
      if (c < 0) FailHere("file ends inside a tag (truncated?)");
      if (c == '>') {
        Get();
        break;
      }
      if (c == '/') {
        Get();
        Expect(">", "a self-closing tag");
        pending_end_ = true;
        break;
      }
      std::string key = ReadName();
      SkipSpaces();
      Expect("=", "an attribute");
      SkipSpaces();
      const int quote = Get();
      if (quote != '"' && quote != '\'')
        FailHere(fmt::format("attribute '{}': expected a quoted value", key));
      std::string value;
      for (;;) {
        const int d = Get();
        if (d < 0) FailHere("file ends inside an attribute value (truncated?)");
        if (d == quote) break;
        if (d == '&') {
          DecodeEntity(&value);
        } else {
          value.push_back(static_cast<char>(d));
        }
      }
      attrs_.emplace_back(std::move(key), std::move(value));
    }
    open_.emplace_back(name_, tag_line_);
    last_was_start_ = true;
    return Token::kStart;
  }
}

std::string XmlReader::ReadText() {
  if (!last_was_start_) FailHere("internal: ReadText() not right after a start tag");
  const std::string element = name_;
  const int start_line = tag_line_;
  std::string text;
  if (pending_end_) {  // <a/>
    Next();
    return text;
  }
  for (;;) {
    const int c = Get();
    if (c < 0)
      throw Error(
          {file_.string(), line_, "<" + element + ">"},
          fmt::format("file ends inside <{}> opened at line {} (truncated?)", element, start_line));
    if (c == '&') {
      DecodeEntity(&text);
      continue;
    }
    if (c != '<') {
      text.push_back(static_cast<char>(c));
      continue;
    }
    if (Peek() == '!') {
      Get();
      if (Peek() == '-') {
        Expect("--", "a comment");
        SkipUntil("-->", "a comment");
      } else {
        Expect("[CDATA[", "a CDATA section");
        std::size_t matched = 0;
        for (;;) {
          const int d = Get();
          if (d < 0) FailHere("file ends inside a CDATA section (truncated?)");
          text.push_back(static_cast<char>(d));
          matched = (d == ']') ? std::min<std::size_t>(matched + 1, 2)
                               : (d == '>' && matched == 2 ? 3 : 0);
          if (matched == 3) {
            text.resize(text.size() - 3);
            break;
          }
        }
      }
      continue;
    }
    if (Peek() != '/')
      throw Error({file_.string(), line_, "<" + element + ">"},
                  "expected text only, found a child element");
    tag_line_ = line_;
    Get();
    name_ = ReadName();
    SkipSpaces();
    Expect(">", "an end tag");
    if (name_ != element)
      throw Error({file_.string(), tag_line_, "</" + name_ + ">"},
                  fmt::format("expected </{}> (opened at line {})", element, start_line));
    open_.pop_back();
    last_was_start_ = false;
    return text;
  }
}

void XmlReader::Skip() {
  if (!last_was_start_) FailHere("internal: Skip() not right after a start tag");
  const std::size_t target = open_.size() - 1;
  while (open_.size() > target) {
    if (Next() == Token::kEof) FailHere("internal: end of file while skipping");
  }
}

}  // namespace wbmo::mocap
