// phasemesh/version.h -- the version of the library.
#ifndef PHASEMESH_VERSION_H
#define PHASEMESH_VERSION_H

#define PHASEMESH_VERSION_MAJOR 0
#define PHASEMESH_VERSION_MINOR 1
#define PHASEMESH_VERSION_PATCH 0
#define PHASEMESH_VERSION_STRING "0.1.0"

#endif // PHASEMESH_VERSION_H
