// A streaming XML reader for MVNX on libxml2's xmlTextReader.
//
// libxml2 reads the file in one pass and keeps only the path from the root to the current
// node, so a recording of several hundred MB is parsed without being loaded into memory.
// It honours the declared encoding (<?xml ... encoding="ISO-8859-1"?>, UTF-16 by its byte
// order mark) and hands out UTF-8. Set up for untrusted files: no network, no external
// entities or DTD loading, entities not substituted (only the five predefined ones and
// character references are decoded; a document that declares its own entities is
// rejected), libxml2's default depth and size limits, nothing printed to stderr.
//
// Every error names the file, the line and the element, e.g.
//   kicking.mvnx:612: </frame>: expected </position> (opened at line 611)
// libxml2's well-formedness errors become wbmo::Error at the line where libxml2 stopped.
// Lines of elements are exact up to line 65534 (libxml2 stores them in 16 bits); beyond,
// a line is that of the text before the tag, exact when tags are on lines of their own
// or preceded by text on their line (as in MVNX).
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "wbmo/common/error.h"

namespace wbmo::mocap {

class XmlReader {
 public:
  enum class Token { kStart, kEnd, kEof };

  explicit XmlReader(const std::filesystem::path& file);
  ~XmlReader();
  XmlReader(const XmlReader&) = delete;
  XmlReader& operator=(const XmlReader&) = delete;

  // Advances to the next start tag, end tag or the end of the file; character
  // data between tags is skipped (use ReadText() right after kStart to get it).
  // A self-closing tag <a/> gives kStart and then kEnd. An empty document (nothing, or
  // no element at all) gives kEof.
  Token Next();

  // Current tag name (for kStart and kEnd) and its attributes (kStart).
  const std::string& name() const { return name_; }
  const std::vector<std::pair<std::string, std::string>>& attributes() const { return attrs_; }
  // Attribute value or nullptr.
  const std::string* Attribute(const std::string& key) const;
  // Line of the current tag (1-based).
  int line() const { return tag_line_; }
  // Number of open elements (after kStart it includes the element just started).
  int depth() const { return static_cast<int>(open_.size()); }

  // After kStart of a leaf element: returns its character data (entities decoded) and
  // consumes the matching end tag. Throws if a child element appears.
  std::string ReadText();
  // After kStart: skips the element with everything in it, consuming its end tag.
  void Skip();

  // Context for an error at the current tag.
  ErrorContext Where() const { return {file_.string(), tag_line_, "<" + name_ + ">"}; }
  const std::filesystem::path& file() const { return file_; }

  // libxml2's state (reader, input file, first error); defined in xml_reader.cc.
  struct Parser;

 private:
  // Reads the next node; returns its libxml2 node type, 0 at the end of the document. Throws the
  // parser's error as wbmo::Error.
  int Read();
  // Throws the first error libxml2 reported.
  [[noreturn]] void FailParse();
  [[noreturn]] void FailHere(const std::string& what) const;
  // Updates line_ from the current text node; returns the line of the current element.
  void TrackTextLine();
  int ElementLine();
  void ReadAttributes();

  std::filesystem::path file_;
  std::unique_ptr<Parser> parser_;
  int line_ = 1;  // line of the parser's last known position (the last text or tag seen)
  int tag_line_ = 0;
  bool seen_element_ = false;
  std::string name_;
  std::vector<std::pair<std::string, std::string>> attrs_;
  std::vector<std::pair<std::string, int>> open_;  // open elements and their lines
  bool pending_end_ = false;                       // a self-closing tag's kEnd is due
  bool last_was_start_ = false;
};

}  // namespace wbmo::mocap
