#pragma once
// Parameters of the coarse air model in an airgrain-cell scene (subsection "Air", used when the
// Effects list names "air"; DESIGN.md §3.4, docs/air_model.md).
#include <string>
#include <vector>

#include "coupled/air_coupling.h"

namespace dealii {
class ParameterHandler;
}

namespace airgrain {

struct CellParameters;

struct AirParameters {
  AirProperties properties;
  AirCouplingSettings coupling;
  double cell_size = 0.0007; // m, target size of a grid cell (the gap gets at least 3 cells)
  double height = 0;         // m, top of the air domain (open); 0: Cell/outer height
  std::vector<std::string> forces{"drag", "pressure gradient"};

  static void declare(dealii::ParameterHandler& prm);
  // Reads the subsection (the caller has entered no subsection); throws InputError naming `file`.
  void parse(dealii::ParameterHandler& prm, const std::string& file);
  // The air grid of the cell: the slab's (x periodic over the slab length, walls across the gap)
  // or, for the sector and the annulus, the cylindrical (theta, r, z) grid (theta periodic over
  // the sector angle or 2 pi, walls at the cylinders); the floor a wall and the top open in both.
  // Throws InputError for a kernel width the grid cannot hold.
  AirGrid grid(const CellParameters& cell, const std::string& file) const;
};

} // namespace airgrain
