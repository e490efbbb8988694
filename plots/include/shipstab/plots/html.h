// Text into HTML: escaping of untrusted text (vessel names, file names, solver messages) and
// the {{placeholder}} filling of the report's page template (plots/templates/report.html).
#pragma once

#include <map>
#include <string>
#include <string_view>

namespace shipstab::plots {

/// Text as HTML character data or a double-quoted attribute value: & < > " become entities; control
/// characters, which HTML does not allow raw, are made visible: C0 (U+0000 to U+001F, except tab
/// and line feed) and DEL as their Control Pictures symbol (U+2400 + c, U+2421), C1 (U+0080 to
/// U+009F) as U+FFFD. Other UTF-8 is kept.
std::string html_escape(std::string_view text);

/// `page` with every `{{key}}` replaced by values.at(key) (inserted as given: escape first).
/// Throws std::invalid_argument naming the key for a placeholder without a value or a `{{`
/// without `}}`.
std::string fill_template(std::string_view page, const std::map<std::string, std::string>& values);

}  // namespace shipstab::plots
