#pragma once
// Text views of kStages, for docs/architecture.md and the test that checks it.

#include <string>

namespace surge::detail {

/// The markdown stage table of docs/architecture.md (between its stage-table markers).
std::string stageTableMarkdown();

/// One line per substep edge, "before -> after", in table order.
std::string stageGraphText();

}  // namespace surge::detail
