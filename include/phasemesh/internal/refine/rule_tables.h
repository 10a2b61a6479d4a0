// phasemesh/internal/refine/rule_tables.h -- OOF2's refinement rules as data
// (reference/oof2-refinement-rules.md sections 7 and 8; OOF2 2.3.3
// refinemethod.py). Not documented API.
//
// One row per candidate: signature, selection mode, interior nodes, children.
// Labels (after rotation): n0..n3 corners; ek.1, ek.2 the new nodes on edge k
// (ek.1 nearer nk); c the mean of the corners; p1..p4 interior points given as
// linear combinations. Children are T(...) or Q(...), counter-clockwise, in
// creation order. Rows of one signature are its candidates in OOF2's order.
#ifndef PHASEMESH_INTERNAL_REFINE_RULE_TABLES_H
#define PHASEMESH_INTERNAL_REFINE_RULE_TABLES_H

namespace phasemesh {
namespace internal {

enum class Rule_selection { fixed, best, best_split };

struct Rule_row {
  const char* signature;
  Rule_selection selection;
  const char* interior; // "" or "c" or "p1=2/3*e3.1+1/3*e1.2;..."
  const char* children;
};

constexpr const char* grid_2222 =
    "p1=2/3*e3.1+1/3*e1.2;p2=1/3*e3.1+2/3*e1.2;p3=2/3*e3.2+1/3*e1.1;p4=1/3*e3.2+2/3*e1.1";

// Section 7 and 7b: the Quick rule set.
constexpr Rule_row quick_rules[] = {
    {"222", Rule_selection::fixed, "c", "Q(n0,e0.1,c,e2.2) Q(n1,e1.1,c,e0.2) Q(n2,e2.1,c,e1.2) T(e0.1,e0.2,c) T(e1.1,e1.2,c) T(e2.1,e2.2,c)"},
    {"221", Rule_selection::fixed, "", "T(n0,e0.1,e2.1) T(e0.1,e1.2,e2.1) T(e2.1,e1.2,n2) Q(e0.1,e0.2,e1.1,e1.2) T(e0.2,n1,e1.1)"},
    {"220", Rule_selection::fixed, "", "Q(n0,e0.1,e1.2,n2) Q(e0.1,e0.2,e1.1,e1.2) T(e0.2,n1,e1.1)"},
    {"211", Rule_selection::fixed, "", "T(n0,e0.1,e2.1) Q(e0.1,e0.2,e1.1,e2.1) T(e0.2,n1,e1.1) T(e2.1,e1.1,n2)"},
    {"210", Rule_selection::fixed, "", "Q(n0,e0.1,e1.1,n2) T(e0.1,e0.2,e1.1) T(e0.2,n1,e1.1)"},
    {"201", Rule_selection::fixed, "", "T(n0,e0.1,e2.1) T(e0.1,e0.2,e2.1) Q(e0.2,n1,n2,e2.1)"},
    {"200", Rule_selection::best, "c", "T(n0,e0.1,n2) T(e0.1,e0.2,n2) T(e0.2,n1,n2)"},
    {"200", Rule_selection::best, "c", "Q(n0,e0.1,c,n2) T(e0.1,e0.2,c) Q(e0.2,n1,n2,c)"},
    {"111", Rule_selection::fixed, "", "T(n0,e0.1,e2.1) T(e0.1,n1,e1.1) T(e1.1,n2,e2.1) T(e0.1,e1.1,e2.1)"},
    {"110", Rule_selection::fixed, "", "Q(n0,e0.1,e1.1,n2) T(e0.1,n1,e1.1)"},
    {"100", Rule_selection::fixed, "", "T(e0.1,n2,n0) T(e0.1,n1,n2)"},
    {"000", Rule_selection::fixed, "", "T(n0,n1,n2)"},
    {"2222", Rule_selection::fixed, grid_2222, "Q(n0,e0.1,p3,e3.2) Q(e0.1,e0.2,p4,p3) Q(e0.2,n1,e1.1,p4) Q(e3.2,p3,p1,e3.1) Q(p3,p4,p2,p1) Q(p4,e1.1,e1.2,p2) Q(e3.1,p1,e2.2,n3) Q(p1,p2,e2.1,e2.2) Q(p2,e1.2,n2,e2.1)"},
    {"2221", Rule_selection::fixed, "", "T(n0,e0.1,e3.1) T(e0.1,e2.2,e3.1) Q(e0.1,e0.2,e2.1,e2.2) Q(e0.2,e1.1,e1.2,e2.1) T(e0.2,n1,e1.1) T(e1.2,n2,e2.1) T(e2.2,n3,e3.1)"},
    {"2220", Rule_selection::fixed, "", "Q(n0,e0.1,e2.2,n3) Q(e0.1,e0.2,e2.1,e2.2) Q(e0.2,e1.1,e1.2,e2.1) T(e0.2,n1,e1.1) T(e1.2,n2,e2.1)"},
    {"2211", Rule_selection::fixed, "", "T(n0,e0.1,e3.1) Q(e0.1,e1.2,e2.1,e3.1) Q(e0.1,e0.2,e1.1,e1.2) T(e0.2,n1,e1.1) T(e1.2,n2,e2.1) T(e2.1,n3,e3.1)"},
    {"2210", Rule_selection::fixed, "", "Q(n0,e0.1,e2.1,n3) Q(e0.1,e1.2,n2,e2.1) Q(e0.1,e0.2,e1.1,e1.2) T(e0.2,n1,e1.1)"},
    {"2201", Rule_selection::fixed, "", "Q(n0,e0.1,e1.2,e3.1) Q(e0.1,e0.2,e1.1,e1.2) T(e0.2,n1,e1.1) Q(e1.2,n2,n3,e3.1)"},
    {"2200", Rule_selection::fixed, "", "T(n0,e0.1,n3) T(e0.1,e1.2,n3) T(e1.2,n2,n3) Q(e0.1,e0.2,e1.1,e1.2) T(e0.2,n1,e1.1)"},
    {"2121", Rule_selection::fixed, "", "T(n0,e0.1,e3.1) T(e0.1,e2.2,e3.1) T(e3.1,e2.2,n3) Q(e0.1,e0.2,e2.1,e2.2) T(e0.2,e1.1,e2.1) T(e0.2,n1,e1.1) T(e1.1,n2,e2.1)"},
    {"2120", Rule_selection::fixed, "", "Q(n0,e0.1,e2.2,n3) Q(e0.1,e0.2,e2.1,e2.2) T(e0.2,e1.1,e2.1) T(e0.2,n1,e1.1) T(e1.1,n2,e2.1)"},
    {"2111", Rule_selection::fixed, "", "T(n0,e0.1,e3.1) Q(e0.1,e2.1,n3,e3.1) T(e0.1,e0.2,e2.1) Q(e0.2,e1.1,n2,e2.1) T(e0.2,n1,e1.1)"},
    {"2110", Rule_selection::fixed, "", "Q(n0,e0.1,e2.1,n3) Q(e0.1,e0.2,e1.1,e2.1) T(e0.2,n1,e1.1) T(e1.1,n2,e2.1)"},
    {"2101", Rule_selection::fixed, "", "T(n0,e0.1,e3.1) Q(e0.1,e0.2,e1.1,e3.1) T(e0.2,n1,e1.1) Q(e3.1,e1.1,n2,n3)"},
    {"2100", Rule_selection::fixed, "", "Q(n0,e0.1,n2,n3) Q(e0.1,e0.2,e1.1,n2) T(e0.2,n1,e1.1)"},
    {"2020", Rule_selection::fixed, "", "Q(n0,e0.1,e2.2,n3) Q(e0.1,e0.2,e2.1,e2.2) Q(e0.2,n1,n2,e2.1)"},
    {"2011", Rule_selection::fixed, "", "T(n0,e0.1,e3.1) Q(e0.1,e0.2,e2.1,e3.1) Q(e0.2,n1,n2,e2.1) T(e2.1,n3,e3.1)"},
    {"2010", Rule_selection::fixed, "", "Q(n0,e0.1,e2.1,n3) T(e0.1,e0.2,e2.1) Q(e0.2,n1,n2,e2.1)"},
    {"2001", Rule_selection::fixed, "", "T(n0,e0.1,e3.1) Q(e0.1,e0.2,n3,e3.1) Q(e0.2,n1,n2,n3)"},
    {"2000", Rule_selection::fixed, "", "T(n0,e0.1,n3) Q(e0.1,e0.2,n2,n3) T(e0.2,n1,n2)"},
    {"1111", Rule_selection::fixed, "c", "Q(n0,e0.1,c,e3.1) Q(e0.1,n1,e1.1,c) Q(c,e1.1,n2,e2.1) Q(e3.1,c,e2.1,n3)"},
    {"1110", Rule_selection::best, "", "Q(n0,e0.1,e2.1,n3) Q(e0.1,n1,e1.1,e2.1) T(e1.1,n2,e2.1)"},
    {"1110", Rule_selection::best, "", "Q(n0,e0.1,e2.1,n3) Q(e0.1,e1.1,n2,e2.1) T(e0.1,n1,e1.1)"},
    {"1100", Rule_selection::best, "c", "Q(n0,e0.1,c,n3) Q(e0.1,n1,e1.1,c) Q(c,e1.1,n2,n3)"},
    {"1100", Rule_selection::best, "c", "T(n0,e0.1,n3) T(e0.1,e1.1,n3) T(e0.1,n1,e1.1) T(e1.1,n2,n3)"},
    {"1010", Rule_selection::fixed, "", "Q(n0,e0.1,e2.1,n3) Q(e0.1,n1,n2,e2.1)"},
    {"1000", Rule_selection::fixed, "", "T(n0,e0.1,n3) T(e0.1,n2,n3) T(e0.1,n1,n2)"},
    {"0000", Rule_selection::fixed, "", "Q(n0,n1,n2,n3)"},
};

} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_INTERNAL_REFINE_RULE_TABLES_H
