#pragma once

//! \file The name table of Weights (enum_names.h): "uniform" / "cotangent", the one spelling
//! sessions, `lap`'s messages and the panels use. to_string(Weights) (laplacian.h) reads it.

#include <string>

#include "engine/geometry/core/enum_names.h"
#include "engine/geometry/operators/laplacian.h"

namespace lapedit {

const NameTable<Weights>& weights_names();

//! \throw InvalidInputException naming the text and the accepted names.
Weights weights_from_string(const std::string& text);

//! "polygon" / "fan": the name table of PolygonOperator.
const NameTable<PolygonOperator>& polygon_operator_names();

}  // namespace lapedit
