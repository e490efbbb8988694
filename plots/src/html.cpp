#include "shipstab/plots/html.h"

#include <stdexcept>

namespace shipstab::plots {

namespace {

// UTF-8 of a code point below U+10000.
void append_utf8(std::string& out, unsigned cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

}  // namespace

std::string html_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    switch (c) {
      case '&':
        out += "&amp;";
        continue;
      case '<':
        out += "&lt;";
        continue;
      case '>':
        out += "&gt;";
        continue;
      case '"':
        out += "&quot;";
        continue;
      case '\t':
      case '\n':
        out += static_cast<char>(c);
        continue;
      default:
        break;
    }
    if (c < 0x20) {
      append_utf8(out, 0x2400 + c);  // ␀ … ␟
    } else if (c == 0x7F) {
      append_utf8(out, 0x2421);  // ␡
    } else if (c == 0xC2 && i + 1 < text.size() &&
               static_cast<unsigned char>(text[i + 1]) >= 0x80 &&
               static_cast<unsigned char>(text[i + 1]) <= 0x9F) {
      append_utf8(out, 0xFFFD);  // a C1 control (U+0080 … U+009F)
      ++i;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out;
}

std::string fill_template(std::string_view page, const std::map<std::string, std::string>& values) {
  std::string out;
  out.reserve(page.size() * 2);
  std::size_t at = 0;
  for (std::size_t open = page.find("{{"); open != std::string_view::npos;
       open = page.find("{{", at)) {
    const std::size_t close = page.find("}}", open + 2);
    if (close == std::string_view::npos)
      throw std::invalid_argument("page template: '{{' without '}}'");
    const std::string key(page.substr(open + 2, close - open - 2));
    const auto value = values.find(key);
    if (value == values.end())
      throw std::invalid_argument("page template: no value for {{" + key + "}}");
    out.append(page.substr(at, open - at));
    out += value->second;
    at = close + 2;
  }
  out.append(page.substr(at));
  return out;
}

}  // namespace shipstab::plots
