#pragma once
// The kernel table of one lane set: included by the translation unit that builds it.

#include "cell_keys.h"
#include "contact_search.h"
#include "elastic_kernels.h"
#include "integrate_kernels.h"
#include "kernel_table.h"
#include "material_list_kernels.h"
#include "pressure_kernels.h"
#include "resort_kernels.h"
#include "spring_kernels.h"

namespace surge::detail {

template <class Lanes>
constexpr KernelTable kernelTableOf(const char* name) {
  return KernelTable{name,
                     Lanes::width,
                     &computeNarrowCellKeys<Lanes>,
                     &splitResortChunk<Lanes>,
                     &mergeResortChunk<Lanes>,
                     &findTileContacts<Lanes>,
                     &computePressureField<Lanes>,
                     &solvePressureAndDampingPairs<Lanes>,
                     &listMaterialContactsOf<Lanes>,
                     &solveElasticWavesOf<Lanes>,
                     &solveSpringWavesOf<Lanes>,
                     &limitVelocity<Lanes>,
                     &move<Lanes>,
                     &limitVelocityAndMove<Lanes>};
}

}  // namespace surge::detail
