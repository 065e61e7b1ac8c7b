#include "core/node.hpp"

#include <thread>

#include <cstring>

namespace hf {

bool same_type(const TypeOps* a, const TypeOps* b) {
  return a == b || (a && b && std::strcmp(a->name, b->name) == 0);
}

void Packet::throw_bad_type(const char* wanted) const {
  throw RuntimeError(std::string("packet of frame ") + std::to_string(ts_.frame) + " holds " +
                     type() + ", expected " + wanted);
}

nlohmann::json Packet::to_json() const {
  nlohmann::json j;
  j["frame"] = ts_.frame;
  j["t"] = ts_.media_time_s;
  j["type"] = type();
  if (empty()) {
    j["value"] = nullptr;
  } else if (ops_->to_json) {
    nlohmann::json v;
    ops_->to_json(data_.get(), v);
    j["value"] = std::move(v);
  } else {
    j["value"] = std::string("<") + type() + " has no JSON form>";
  }
  return j;
}

const ParamSpec* NodeSpec::find_param(std::string_view n) const {
  for (const auto& p : params)
    if (p.name == n) return &p;
  return nullptr;
}

bool NodeSpec::runs_on_flush(const Packet* const* in) const {
  if (flush) return true;
  bool any = false;
  for (size_t i = 0; i < inputs.size(); ++i) {
    if (!in[i]->empty())
      any = true;
    else if (!inputs[i].optional)
      return false;
  }
  return any;
}

int NodeSpec::input_index(std::string_view n) const {
  for (size_t i = 0; i < inputs.size(); ++i)
    if (inputs[i].name == n) return static_cast<int>(i);
  return -1;
}

int NodeSpec::output_index(std::string_view n) const {
  for (size_t i = 0; i < outputs.size(); ++i)
    if (outputs[i].name == n) return static_cast<int>(i);
  return -1;
}

void ParamSet::apply(void* params) const {
  for (size_t i = 0; i < values_.size(); ++i) spec_->params[i].set(params, values_[i]);
}

std::filesystem::path NodeEnv::output_path(const std::string& p) const {
  std::filesystem::path path(p);
  if (path.is_relative()) path = out_dir / path;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  return path;
}

bool ProcessContext::wait_until(std::chrono::steady_clock::time_point t) const {
  constexpr auto kSlice = std::chrono::milliseconds(10);
  while (!stopping()) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= t) return true;
    std::this_thread::sleep_for(std::min<std::chrono::steady_clock::duration>(t - now, kSlice));
  }
  return false;
}

void CorruptInputs::add(const std::string& what) {
  if (strict_) throw RuntimeError("corrupt input (--strict): " + what);
  std::lock_guard lock(mu_);
  ++count_;
  if (examples_.size() < kExamples) examples_.push_back(what);
}

uint64_t CorruptInputs::count() const {
  std::lock_guard lock(mu_);
  return count_;
}

std::vector<std::string> CorruptInputs::examples() const {
  std::lock_guard lock(mu_);
  return examples_;
}

void ProcessContext::corrupt_input(const std::string& what) {
  if (!corrupt_) throw RuntimeError("corrupt input: " + what);
  corrupt_->add(what);
}

void ProcessContext::no_port(const char* kind, std::string_view port) const {
  throw std::logic_error("node '" + spec_.name + "' has no " + kind + " port '" +
                         std::string(port) + "'");
}

}  // namespace hf
