// The drag laws compiled into the library; each is defined in its own file.
#pragma once

#include "cfddem/drag.hpp"

namespace cfddem {

struct DiFeliceDrag final : DragLaw {
  double coefficient(const DragQuery& q) const override;
};

}  // namespace cfddem
