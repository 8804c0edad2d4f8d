#include "app/options.h"

#include <algorithm>
#include <sstream>
#include <utility>

#include "trigrasp/error.h"

namespace trigrasp::app {

int OptionTable::CheckIndex(const std::string& name, std::function<bool(std::string*)> is_valid) {
  for (std::size_t i = 0; i < checks_.size(); ++i) {
    if (checks_[i].name == name) return static_cast<int>(i);
  }
  checks_.push_back({name, std::move(is_valid)});
  return static_cast<int>(checks_.size()) - 1;
}

std::size_t OptionTable::IndexOf(const std::string& name) const {
  for (std::size_t i = 0; i < options_.size(); ++i) {
    if (options_[i].name == name) return i;
  }
  return options_.size();
}

void OptionTable::Append(OptionTable other) {
  for (std::size_t i = 0; i < other.options_.size(); ++i) {
    Binding b = std::move(other.bindings_[i]);
    if (b.target_check >= 0) {
      Check& check = other.checks_[static_cast<std::size_t>(b.target_check)];
      b.target_check = CheckIndex(check.name, check.is_valid);
    }
    options_.push_back(std::move(other.options_[i]));
    bindings_.push_back(std::move(b));
  }
}

void OptionTable::Refuse(const std::vector<std::string>& names, const std::string& message) {
  for (const std::string& name : names) {
    Option& option = (*this)[name];
    option.help.clear();
    option.refusal = message;
  }
}

void OptionTable::Remove(const std::vector<std::string>& names) {
  for (const std::string& name : names) {
    const std::size_t i = IndexOf(name);
    if (i == options_.size()) continue;
    options_.erase(options_.begin() + static_cast<std::ptrdiff_t>(i));
    bindings_.erase(bindings_.begin() + static_cast<std::ptrdiff_t>(i));
  }
}

const Option* OptionTable::Find(const std::string& name) const {
  const std::size_t i = IndexOf(name);
  return i < options_.size() ? &options_[i] : nullptr;
}

Option& OptionTable::operator[](const std::string& name) {
  const std::size_t i = IndexOf(name);
  TRIGRASP_CHECK(i < options_.size(), ("no option " + name + " in the table").c_str());
  return options_[i];
}

const Option* OptionTable::FindFlag(const std::string& flag) const {
  for (const Option& o : options_) {
    if (o.flag == flag) return &o;
  }
  return nullptr;
}

std::optional<OptionValue> OptionTable::Value(const std::string& name) const {
  const std::size_t i = IndexOf(name);
  if (i == options_.size() || !bindings_[i].get) return std::nullopt;
  return bindings_[i].get();
}

void OptionTable::Set(const std::map<std::string, OptionValue>& given) {
  for (const auto& [name, value] : given) {
    if (IndexOf(name) == options_.size()) throw InputError("no option " + name);
  }
  failed_.reset();
  culprits_.assign(checks_.size(), "");
  last_given_.assign(checks_.size(), "");
  for (std::size_t i = 0; i < options_.size(); ++i) {
    const auto it = given.find(options_[i].name);
    if (it == given.end()) continue;
    const Option& option = options_[i];
    const Binding& b = bindings_[i];
    if (!option.refusal.empty()) throw OptionError(option.name, option.refusal);
    try {
      b.set(it->second);
    } catch (const OptionError&) {
      throw;
    } catch (const InputError& e) {
      throw OptionError(option.name, e.what());
    }
    std::string why;
    if (b.check && !failed_ && !b.check(&why)) failed_.emplace(option.name, why);
    // A target that fails its check blames the first of its options given since it last passed
    // (or since the start, when its defaults fail it: an option required to be given), else the
    // last of its options given (another target's option made it fail).
    for (std::size_t c = 0; c < checks_.size(); ++c) {
      const bool own = b.target_check == static_cast<int>(c);
      if (own) last_given_[c] = option.name;
      if (checks_[c].is_valid(nullptr)) {
        culprits_[c].clear();
      } else if (culprits_[c].empty() && own) {
        culprits_[c] = option.name;
      }
    }
  }
}

void OptionTable::Validate() const {
  if (failed_) throw OptionError(failed_->first, failed_->second);
  for (std::size_t c = 0; c < checks_.size(); ++c) {
    std::string why;
    if (checks_[c].is_valid(&why)) continue;
    std::string culprit = c < culprits_.size() ? culprits_[c] : "";
    if (culprit.empty() && c < last_given_.size()) culprit = last_given_[c];
    if (culprit.empty()) throw InputError(why);
    throw OptionError(culprit, why);
  }
}

Option MakeOption(std::string name, std::string flag, OptionType type, std::string metavar,
                  std::string help, std::string section) {
  Option o;
  o.name = std::move(name);
  o.flag = std::move(flag);
  o.type = type;
  o.metavar = std::move(metavar);
  o.help = std::move(help);
  o.section = std::move(section);
  return o;
}

std::string OneOf(const std::vector<std::string>& names) {
  std::string text;
  for (std::size_t i = 0; i < names.size(); ++i) {
    text += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  }
  return text;
}

const std::string& Choose(const OptionValue& value, const std::vector<std::string>& choices) {
  const std::string& text = std::get<std::string>(value);
  if (std::find(choices.begin(), choices.end(), text) == choices.end()) {
    throw InputError("expected " + OneOf(choices) + ", got '" + text + "'");
  }
  return text;
}

std::vector<std::string> WrapText(const std::string& text, std::size_t width) {
  std::vector<std::string> lines;
  std::istringstream paragraphs(text);
  std::string paragraph;
  while (std::getline(paragraphs, paragraph)) {
    std::istringstream words(paragraph);
    std::string word, line;
    while (words >> word) {
      if (!line.empty() && line.size() + 1 + word.size() > width) {
        lines.push_back(line);
        line.clear();
      }
      line += (line.empty() ? "" : " ") + word;
    }
    lines.push_back(line);
  }
  return lines;
}

}  // namespace trigrasp::app
