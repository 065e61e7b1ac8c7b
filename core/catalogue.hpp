// The node catalogue, generated from the node specs: plain text (`handflow nodes [NAME]`),
// Markdown (`--markdown`, committed as nodes/CATALOGUE.md) and JSON (`--json`).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/node.hpp"

namespace hf {

std::string catalogue_text(const std::vector<const NodeSpec*>& specs, bool detailed);
std::string catalogue_markdown(const std::vector<const NodeSpec*>& specs);
nlohmann::json catalogue_json(const std::vector<const NodeSpec*>& specs);

}  // namespace hf
