/*
 * kerf.h - the umbrella header of libkerf, the kerf offset kernel.
 *
 * Include this, or the per-concern headers it includes.  Conventions (normal,
 * curvature sign, array layout, status codes, ownership) are stated once in
 * kerf/common.h and in docs/conventions.md.
 */
#ifndef KERF_H
#define KERF_H

#include "kerf/common.h"
#include "kerf/bezier.h"
#include "kerf/bspline.h"
#include "kerf/curve.h"
#include "kerf/frame.h"
#include "kerf/solve.h"
#include "kerf/offset.h"
#include "kerf/intersect.h"
#include "kerf/trim.h"
#include "kerf/surface.h"

#endif /* KERF_H */
