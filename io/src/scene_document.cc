#include "scene_document.h"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <utility>

#include "orthodyn/core/math.h"
#include "orthodyn/io/scene_error.h"

namespace orthodyn::internal {
namespace {

std::string Allowed(std::initializer_list<const char*> names) {
  std::string out;
  for (const char* n : names) out += fmt::format("{}'{}'", out.empty() ? "" : ", ", n);
  return out.empty() ? std::string("none") : out;
}

bool Contains(std::initializer_list<const char*> names, const char* name) {
  for (const char* n : names) {
    if (std::strcmp(n, name) == 0) return true;
  }
  return false;
}

// A whole token as a finite double, or nullopt.
std::optional<double> ParseDouble(const std::string& token) {
  if (token.empty()) return std::nullopt;
  errno = 0;
  char* end = nullptr;
  const double value = std::strtod(token.c_str(), &end);
  if (end != token.c_str() + token.size() || errno == ERANGE || !std::isfinite(value)) {
    return std::nullopt;
  }
  return value;
}

std::vector<std::string> Tokens(const std::string& text) {
  std::vector<std::string> tokens;
  std::string current;
  for (const char c : text) {
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == ',') {
      if (!current.empty()) tokens.push_back(std::move(current));
      current.clear();
    } else {
      current += c;
    }
  }
  if (!current.empty()) tokens.push_back(std::move(current));
  return tokens;
}

}  // namespace

std::vector<const SceneElement*> Children(const SceneElement& parent, const char* tag) {
  std::vector<const SceneElement*> out;
  for (const SceneElement* e = parent.FirstChildElement(tag); e != nullptr;
       e = e->NextSiblingElement(tag)) {
    out.push_back(e);
  }
  return out;
}

SceneDocument::SceneDocument(const std::string& xml, std::string source)
    : source_(std::move(source)) {
  if (doc_.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS) {
    // ErrorStr() repeats the id and the line before its detail: keep the detail alone
    std::string detail = doc_.ErrorStr() ? doc_.ErrorStr() : "";
    const size_t at = detail.find("Line number=");
    const size_t colon = at == std::string::npos ? at : detail.find(": ", at);
    detail = colon == std::string::npos ? std::string() : ": " + detail.substr(colon + 2);
    throw SceneError(fmt::format("{}:{}: malformed XML: {}{}", source_, doc_.ErrorLineNum(),
                                 doc_.ErrorName(), detail));
  }
  const SceneElement* root = doc_.RootElement();
  if (root == nullptr) throw SceneError(fmt::format("{}: malformed XML: no root element", source_));
  if (std::strcmp(root->Name(), "scene") != 0) {
    Fail(*root, "the root element must be <scene>");
  }
}

std::string SceneDocument::Line(const SceneElement& e) const {
  return fmt::format("{}:{}", source_, e.GetLineNum());
}

std::string SceneDocument::Label(const SceneElement& e) const {
  const char* name = e.Attribute("name");
  if (name != nullptr) return fmt::format("{}: {} '{}'", Line(e), e.Name(), name);
  return fmt::format("{}: <{}>", Line(e), e.Name());
}

void SceneDocument::Fail(const SceneElement& e, std::string_view problem) const {
  throw SceneError(fmt::format("{}: {}", Label(e), problem));
}

void SceneDocument::CheckAttributes(const SceneElement& e,
                                    std::initializer_list<const char*> allowed) const {
  for (const tinyxml2::XMLAttribute* a = e.FirstAttribute(); a != nullptr; a = a->Next()) {
    if (!Contains(allowed, a->Name())) {
      Fail(e, fmt::format("unknown attribute '{}' (allowed: {})", a->Name(), Allowed(allowed)));
    }
  }
}

void SceneDocument::CheckChildren(const SceneElement& e,
                                  std::initializer_list<const char*> allowed) const {
  for (const SceneElement* c = e.FirstChildElement(); c != nullptr; c = c->NextSiblingElement()) {
    if (!Contains(allowed, c->Name())) {
      Fail(*c, fmt::format("unknown element in <{}> (allowed: {})", e.Name(), Allowed(allowed)));
    }
  }
}

std::optional<std::string> SceneDocument::OptionalString(const SceneElement& e,
                                                         const char* name) const {
  const char* value = e.Attribute(name);
  if (value == nullptr) return std::nullopt;
  return std::string(value);
}

std::string SceneDocument::String(const SceneElement& e, const char* name) const {
  std::optional<std::string> value = OptionalString(e, name);
  if (!value) Fail(e, fmt::format("missing required attribute '{}'", name));
  return *value;
}

std::vector<double> SceneDocument::Numbers(const SceneElement& e, const char* name) const {
  const std::string text = String(e, name);
  std::vector<double> out;
  for (const std::string& token : Tokens(text)) {
    const std::optional<double> value = ParseDouble(token);
    if (!value) {
      Fail(e, fmt::format("attribute '{}' = '{}': '{}' is not a finite number", name, text, token));
    }
    out.push_back(*value);
  }
  return out;
}

double SceneDocument::Number(const SceneElement& e, const char* name) const {
  const std::vector<double> n = Numbers(e, name);
  if (n.size() != 1) {
    Fail(e, fmt::format("attribute '{}' = '{}': expected one number, got {}", name,
                        e.Attribute(name), n.size()));
  }
  return n[0];
}

double SceneDocument::Number(const SceneElement& e, const char* name, double fallback) const {
  return e.Attribute(name) ? Number(e, name) : fallback;
}

Vec3 SceneDocument::Vector(const SceneElement& e, const char* name) const {
  const std::vector<double> n = Numbers(e, name);
  if (n.size() != 3) {
    Fail(e, fmt::format("attribute '{}' = '{}': expected 3 numbers, got {}", name,
                        e.Attribute(name), n.size()));
  }
  return Vec3(n[0], n[1], n[2]);
}

Vec3 SceneDocument::Vector(const SceneElement& e, const char* name, const Vec3& fallback) const {
  return e.Attribute(name) ? Vector(e, name) : fallback;
}

bool SceneDocument::Bool(const SceneElement& e, const char* name, bool fallback) const {
  const std::optional<std::string> value = OptionalString(e, name);
  if (!value) return fallback;
  if (*value == "true" || *value == "1") return true;
  if (*value == "false" || *value == "0") return false;
  Fail(e, fmt::format("attribute '{}' = '{}': expected true or false", name, *value));
}

Mat34 SceneDocument::Pose(const SceneElement& e) const {
  Mat34 X;
  X.leftCols<3>() = RotationFromRpy(Vector(e, "rpy", Vec3::Zero()));
  X.col(3) = Vector(e, "xyz", Vec3::Zero());
  return X;
}

std::vector<std::string> SceneDocument::Names(const SceneElement& e, const char* name) const {
  const std::optional<std::string> text = OptionalString(e, name);
  return text ? Tokens(*text) : std::vector<std::string>();
}

}  // namespace orthodyn::internal
