#pragma once
// Peer codes through the same catalogue: a two-body impact of the catalogue (verification/catalogue,
// the Chung & Ooi groups) is written as the peer's input deck, run by the peer's executable, and its
// trajectory (one dump frame per step) measured by the same ImpactMeter as this code's impacts.
// Decks, parameter mappings and the differences by design: docs/verification.md, peer codes.
#include <string>
#include <vector>

#include "catalogue/catalogue.hpp"

namespace dem::verification::peers {

// The peers known: "liggghts" (LIGGGHTS-PUBLIC 3.8, Debian's liggghts) and "lammps" (LAMMPS, Debian's lammps).
const std::vector<std::string>& peer_names();
// The executable of the peer on PATH ("liggghts", "lmp"), or empty if it is not installed.
std::string find_executable(const std::string& peer);

// Runs impacts in `peer` (executable `exe`), each in a fresh folder under `workdir`. An impact the peer
// cannot run or that does not separate gives NaN quantities (so its cases fail) and its message in
// `errors()`.
class PeerRunner {
 public:
  PeerRunner(std::string peer, std::string exe, std::string workdir);
  ImpactResult operator()(const ImpactSetup& s);
  const std::vector<std::string>& errors() const { return errors_; }

 private:
  std::string peer_, exe_, workdir_;
  int count_ = 0;
  std::vector<std::string> errors_;
};

// Why `peer` fails a case by design (a documented difference of its contact model from the
// catalogue's reference), or empty when none is known.
std::string design_note(const std::string& peer, const std::string& case_name);

}  // namespace dem::verification::peers
