// Precompiled header of the shatter library: the heavy deal.II headers that
// nearly every translation unit includes.  Not a public header.
#include <deal.II/base/exceptions.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>
#include <deal.II/base/timer.h>

#include <deal.II/grid/tria.h>

#include <array>
#include <string>
#include <vector>
