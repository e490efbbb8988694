// html_escape and fill_template (plots/src/html.cpp).
#include "shipstab/plots/html.h"

#include <gtest/gtest.h>

#include <stdexcept>

using shipstab::plots::fill_template;
using shipstab::plots::html_escape;

TEST(HtmlEscape, MarkupCharactersBecomeEntities) {
  EXPECT_EQ(html_escape("a < b && c > \"d\""), "a &lt; b &amp;&amp; c &gt; &quot;d&quot;");
  EXPECT_EQ(html_escape("<script>alert(1)</script>"), "&lt;script&gt;alert(1)&lt;/script&gt;");
  EXPECT_EQ(html_escape("ψ = 0.5 rad, λ₁ — ok"), "ψ = 0.5 rad, λ₁ — ok");  // UTF-8 kept
  EXPECT_EQ(html_escape("tab\tand\nline"), "tab\tand\nline");
}

TEST(HtmlEscape, ControlCharactersAreMadeVisible) {
  // C0 controls as Control Pictures (U+2400 + c), DEL as U+2421, C1 (UTF-8 C2 80..9F) as U+FFFD.
  EXPECT_EQ(html_escape(std::string("a\x01z", 3)), "a\u2401z");
  EXPECT_EQ(html_escape(std::string("\0", 1)), "\u2400");
  EXPECT_EQ(html_escape("\x1b[31mred"), "\u241b[31mred");
  EXPECT_EQ(html_escape("\r"), "\u240d");
  EXPECT_EQ(html_escape("\x7f"), "\u2421");
  EXPECT_EQ(html_escape("x\xc2\x85y"), "x\ufffdy");
  EXPECT_EQ(html_escape("\xc2\xa0"), "\xc2\xa0");  // U+00A0 is not a control
  for (int c = 0; c < 0x20; ++c) {
    const std::string out = html_escape(std::string(1, static_cast<char>(c)));
    if (c == '\t' || c == '\n') continue;
    for (const char b : out) EXPECT_GE(static_cast<unsigned char>(b), 0x80u) << c;
  }
}

TEST(FillTemplate, ReplacesEveryPlaceholder) {
  EXPECT_EQ(fill_template("<p>{{a}} and {{b}}{{a}}</p>{x}", {{"a", "1"}, {"b", "<i>2</i>"}}),
            "<p>1 and <i>2</i>1</p>{x}");
  EXPECT_EQ(fill_template("no placeholders", {}), "no placeholders");
  EXPECT_THROW(fill_template("{{missing}}", {{"a", "1"}}), std::invalid_argument);
  EXPECT_THROW(fill_template("{{open", {}), std::invalid_argument);
}
