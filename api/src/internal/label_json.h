// The free-text `label` every compute request may carry ("pump 3, drive end"): the field's
// schema, added to every route's request schema, and the checks the schema keywords cannot say.
//
// The label is part of the normalized request, so it is part of the run id: two identical
// computations with different labels are two runs. A run is what its permalink shows, and a
// page that says "pump 3" must not show "pump 4" because someone later computed the same
// numbers under another name; the price is one more computation of a cheap request, and no
// store migration (docs/API.md "Labels").
#pragma once

#include <nlohmann/json.hpp>

namespace srblab::api::internal {

// The longest label, in characters (Unicode code points): a line of a table, not a document.
inline constexpr std::size_t kMaxLabelCharacters = 200;

nlohmann::json LabelFieldSchema();

// The request's label, if it has one, is valid UTF-8 without control characters (Unicode Cc:
// U+0000..U+001F, U+007F..U+009F) and without the bidirectional embedding, override and isolate
// controls (U+202A..U+202E, U+2066..U+2069) that make a displayed text read other than it is
// stored. @throws ApiError 400 naming "label".
void CheckLabel(const nlohmann::json& request);

}  // namespace srblab::api::internal
