// phasemesh/internal/refine/rules.h -- the rule tables parsed once into
// candidates. Not documented API.
#ifndef PHASEMESH_INTERNAL_REFINE_RULES_H
#define PHASEMESH_INTERNAL_REFINE_RULES_H

#include <phasemesh/internal/refine/rule_tables.h>

#include <cstddef>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

namespace phasemesh {
namespace internal {

/// A node named in a rule: corner k, the w-th new node on edge k, the centre,
/// or interior point p_k.
struct Rule_label {
  enum Kind { corner, edge, centre, point } kind = corner;
  int index = 0; // corner or edge number, or point number (0 for p1)
  int which = 0; // 0 for ek.1, 1 for ek.2
};

struct Rule_term {
  long numerator, denominator;
  Rule_label label;
};

struct Rule_candidate {
  std::vector<std::vector<Rule_term>> points; // p1, p2, ... as linear combinations
  std::vector<std::vector<Rule_label>> children;
};

struct Rule {
  Rule_selection selection = Rule_selection::fixed;
  std::vector<Rule_candidate> candidates;
};

inline Rule_label parse_rule_label(const std::string& s) {
  Rule_label l;
  if (s == "c") {
    l.kind = Rule_label::centre;
  } else if (s[0] == 'n') {
    l.kind = Rule_label::corner;
    l.index = s[1] - '0';
  } else if (s[0] == 'e') {
    l.kind = Rule_label::edge;
    l.index = s[1] - '0';
    l.which = s[3] - '1';
  } else {
    l.kind = Rule_label::point;
    l.index = s[1] - '1';
  }
  return l;
}

inline std::vector<std::vector<Rule_label>> parse_rule_children(const std::string& text) {
  std::vector<std::vector<Rule_label>> children;
  std::size_t at = 0;
  while ((at = text.find('(', at)) != std::string::npos) {
    const std::size_t end = text.find(')', at);
    std::vector<Rule_label> child;
    std::size_t start = at + 1;
    while (start < end) {
      std::size_t comma = text.find(',', start);
      if (comma == std::string::npos || comma > end) comma = end;
      child.push_back(parse_rule_label(text.substr(start, comma - start)));
      start = comma + 1;
    }
    children.push_back(child);
    at = end;
  }
  return children;
}

// "p1=2/3*e3.1+1/3*e1.2;p2=..." -> one combination per point.
inline std::vector<std::vector<Rule_term>> parse_rule_points(const std::string& text) {
  std::vector<std::vector<Rule_term>> points;
  if (text.empty() || text == "c") return points;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find(';', start);
    if (end == std::string::npos) end = text.size();
    const std::string definition = text.substr(text.find('=', start) + 1, end - text.find('=', start) - 1);
    std::vector<Rule_term> terms;
    std::size_t t = 0;
    while (t < definition.size()) {
      std::size_t plus = definition.find('+', t);
      if (plus == std::string::npos) plus = definition.size();
      const std::string term = definition.substr(t, plus - t); // "2/3*e3.1"
      const std::size_t slash = term.find('/'), star = term.find('*');
      terms.push_back({std::atol(term.substr(0, slash).c_str()),
                       std::atol(term.substr(slash + 1, star - slash - 1).c_str()),
                       parse_rule_label(term.substr(star + 1))});
      t = plus + 1;
    }
    points.push_back(terms);
    start = end + 1;
  }
  return points;
}

template <std::size_t N>
std::map<std::string, Rule> parse_rule_set(const Rule_row (&rows)[N]) {
  std::map<std::string, Rule> rules;
  for (const Rule_row& row : rows) {
    Rule& rule = rules[row.signature];
    rule.selection = row.selection;
    rule.candidates.push_back({parse_rule_points(row.interior), parse_rule_children(row.children)});
  }
  return rules;
}

inline const std::map<std::string, Rule>& quick_rule_set() {
  static const std::map<std::string, Rule> rules = parse_rule_set(quick_rules);
  return rules;
}

/// The Large rules, with Quick's for the signatures Large has none for
/// (000, 100, 0000).
inline const std::map<std::string, Rule>& large_rule_set() {
  static const std::map<std::string, Rule> rules = [] {
    std::map<std::string, Rule> r = parse_rule_set(large_rules);
    for (const auto& [signature, rule] : quick_rule_set()) r.emplace(signature, rule);
    return r;
  }();
  return rules;
}

/// OOF2's theVeryBest expansion: every candidate with q quads becomes 3^q
/// variants (each quad kept, split along a-c, or split along b-d; the last
/// quad varying fastest), whose children are the candidate's triangles in
/// order followed by its quads or their halves in order.
inline std::vector<Rule_candidate> split_variants(const std::vector<Rule_candidate>& candidates) {
  std::vector<Rule_candidate> variants;
  for (const Rule_candidate& c : candidates) {
    std::vector<std::vector<Rule_label>> triangles, quads;
    for (const auto& child : c.children) (child.size() == 3 ? triangles : quads).push_back(child);
    if (quads.empty()) {
      variants.push_back(c);
      continue;
    }
    std::vector<int> choice(quads.size(), 0); // 0 none, 1 left (a-c), 2 right (b-d)
    for (;;) {
      Rule_candidate v{c.points, triangles};
      for (std::size_t k = 0; k < quads.size(); ++k) {
        const auto& q = quads[k];
        if (choice[k] == 0) {
          v.children.push_back(q);
        } else if (choice[k] == 1) {
          v.children.push_back({q[0], q[1], q[2]});
          v.children.push_back({q[0], q[2], q[3]});
        } else {
          v.children.push_back({q[0], q[1], q[3]});
          v.children.push_back({q[1], q[2], q[3]});
        }
      }
      variants.push_back(v);
      std::size_t k = quads.size();
      while (k > 0 && choice[k - 1] == 2) choice[--k] = 0;
      if (k == 0) break;
      ++choice[k - 1];
    }
  }
  return variants;
}

} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_INTERNAL_REFINE_RULES_H
