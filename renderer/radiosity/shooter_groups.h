#pragma once
// Shooters made of several patches (Cohen, Greenberg, Immel, Brock 1986, "An efficient radiosity
// approach for realistic image synthesis": substructuring). Light is received by the fine
// patches, but shot from groups of neighbouring patches of one grid: the g x g cells of a
// triangle's n x n grid that make up one cell of its (n / g) x (n / g) grid, a triangle again.
// A group shoots its members' summed unshot power from one form-factor row at its centre and
// zeroes every member's unshot; so a progressive solve needs about g^2 times fewer rows and
// shots, while the radiosity it builds up keeps the fine patches' resolution.
//
// Emitting patches stay groups of one, so the first bounce (direct light) stays as sharp as the
// patches. With g = 1 every patch is its own group, group id = patch id: the classic solve.
// Groups are a function of the mesh alone, so a farm master and its workers, who each have the
// mesh, agree on them (and on the ids that rounds name).
#include <Imath/ImathVec.h>

#include <cstdint>
#include <vector>

namespace tessera::radiosity {

struct PatchMesh;

struct ShooterGroup {
  uint32_t firstMember = 0;  // members are ShooterGroups::members[firstMember, +memberCount)
  uint32_t memberCount = 0;
  double area = 0.0;                    // the members' summed area
  Imath::V3f centre{0.0f, 0.0f, 0.0f};  // area-weighted mean of the members' centres
  Imath::V3f normal{0.0f, 0.0f, 1.0f};  // the members' (they lie in one plane)
  int orientation = 0;                  // the first member: its edge turns the hemicube
};

struct ShooterGroups {
  std::vector<ShooterGroup> groups;  // ordered by first member, so g = 1 gives id = patch id
  std::vector<uint32_t> members;     // patch ids, increasing within a group
  std::vector<int> groupOf;          // per patch

  size_t size() const { return groups.size(); }
  const uint32_t* begin(int group) const { return members.data() + groups[group].firstMember; }
  const uint32_t* end(int group) const { return begin(group) + groups[group].memberCount; }
};

// Groups of `cellsPerSide` x `cellsPerSide` cells (a power of two; a triangle cut into fewer
// divisions is one group) of the non-emitting patches of every triangle's grid, one side at a
// time; emitting patches alone.
ShooterGroups groupShooters(const PatchMesh& mesh, int cellsPerSide);

}  // namespace tessera::radiosity
