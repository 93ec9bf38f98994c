#pragma once
// The page of `torq view`: one self-contained HTML file, the template viewer/page.html with
// the viewer's script bundle (built from viewer/src at build time) and the data embedded.
#include <string>
#include <string_view>

namespace torq::viewer {

/// The page with `data_json` (the one JSON object the script reads) embedded. The data is
/// escaped with escape_json_for_script, so no text in it can end its script element.
std::string view_page_html(std::string_view data_json);

/// JSON text that is the same JSON inside <script type="application/json">: every `<`, `>`
/// and `&` (which occur only inside strings) becomes its \u escape, so names from files
/// such as "</script><script>" stay text.
std::string escape_json_for_script(std::string_view json);

}  // namespace torq::viewer
