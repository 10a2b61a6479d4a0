// phasemesh/assertions.h -- precondition and assertion macros.
//
// They are CGAL's checks (CGAL/assertions.h) under phasemesh's names, so they
// obey CGAL_NDEBUG / NDEBUG and CGAL's failure behaviour. They guard against
// programming errors only; invalid user input throws an exception from
// phasemesh/exceptions.h whatever the build type.
#ifndef PHASEMESH_ASSERTIONS_H
#define PHASEMESH_ASSERTIONS_H

#include <CGAL/assertions.h>

#define PHASEMESH_precondition(EX) CGAL_precondition(EX)
#define PHASEMESH_precondition_msg(EX, MSG) CGAL_precondition_msg(EX, MSG)
#define PHASEMESH_assertion(EX) CGAL_assertion(EX)
#define PHASEMESH_assertion_msg(EX, MSG) CGAL_assertion_msg(EX, MSG)
#define PHASEMESH_postcondition(EX) CGAL_postcondition(EX)

#endif // PHASEMESH_ASSERTIONS_H
