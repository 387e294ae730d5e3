/* internal.h - everything of libddh's internals, for a file that needs it all: base.h
 * (errors, numbers, units), components/component.h (the component interface),
 * model/model.h (the compiled model), sim/eval.h (evaluation). The layers depend one way:
 * base <- component interface <- model <- simulation. */
#ifndef DDH_INTERNAL_H
#define DDH_INTERNAL_H

#include "base.h"
#include "components/component.h"
#include "model/model.h"
#include "sim/eval.h"

#endif
