#pragma once
// Text made safe inside HTML or XML: usolver-report's pages and the QTM RT server's parameters.
#include <string>
#include <string_view>

namespace usolver {

/// `text` with &, <, > and " as their entities (&amp; &lt; &gt; &quot;): safe as element text
/// and inside a double-quoted attribute.
std::string escape_markup(std::string_view text);

}  // namespace usolver
