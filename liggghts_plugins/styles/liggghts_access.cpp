// Explicit-instantiation access idiom (as in coupler/src/liggghts_private_access.cpp):
// template arguments of an explicit instantiation may name protected members, and the friend
// defined by the instantiation returns the member pointer. Member types are those of Debian's
// LIGGGHTS 3.8.0 headers; a mismatch fails to compile, never at run time.
#include "liggghts_access.h"

#include <cstring>

#include "comm.h"
#include "fix_gravity.h"
#include "fix_template_multisphere.h"
#include "fix_wall_gran.h"
#include "integrate.h"
#include "modify.h"
#include "neighbor.h"
#include "primitive_wall.h"

namespace movbed::styles {
namespace {

using LAMMPS_NS::FixTemplateMultiplespheres;
using LAMMPS_NS::FixTemplateMultisphere;
using LAMMPS_NS::FixTemplateSphere;
using Vec3 = double[3];
using Mat3 = double[3][3];

template <class Tag, typename Tag::type Member>
struct Expose {
  friend typename Tag::type member_of(Tag) { return Member; }
};

// One tag per member: Tag::type is the member pointer type, member_of(Tag{}) its value.
#define MOVBED_EXPOSE(TAG, CLASS, TYPE, MEMBER) \
  struct TAG {                                  \
    using type = TYPE CLASS::*;                 \
    friend type member_of(TAG);                 \
  };                                            \
  template struct Expose<TAG, &CLASS::MEMBER>

using DoublePtrPtr = double**;
using DoublePtr = double*;
MOVBED_EXPOSE(NSpheres, FixTemplateMultiplespheres, int, nspheres);
MOVBED_EXPOSE(XSphere, FixTemplateMultiplespheres, DoublePtrPtr, x_sphere);
MOVBED_EXPOSE(RSphere, FixTemplateMultiplespheres, DoublePtr, r_sphere);
MOVBED_EXPOSE(XBound, FixTemplateMultiplespheres, Vec3, x_bound);
MOVBED_EXPOSE(REquiv, FixTemplateMultiplespheres, double, r_equiv);
MOVBED_EXPOSE(MassSet, FixTemplateMultisphere, bool, mass_set_);
MOVBED_EXPOSE(Moi, FixTemplateMultisphere, Mat3, moi_);
MOVBED_EXPOSE(Inertia, FixTemplateMultisphere, Vec3, inertia_);
MOVBED_EXPOSE(ExSpace, FixTemplateMultisphere, Vec3, ex_space_);
MOVBED_EXPOSE(EySpace, FixTemplateMultisphere, Vec3, ey_space_);
MOVBED_EXPOSE(EzSpace, FixTemplateMultisphere, Vec3, ez_space_);
MOVBED_EXPOSE(Displace, FixTemplateMultisphere, DoublePtrPtr, displace_);
MOVBED_EXPOSE(XcmToXb, FixTemplateMultisphere, Vec3, xcm_to_xb_body_);
MOVBED_EXPOSE(VolumeExpect, FixTemplateSphere, double, volume_expect);
MOVBED_EXPOSE(MassExpect, FixTemplateSphere, double, mass_expect);
using CharPtrPtr = char**;
using IntPtr = int*;
MOVBED_EXPOSE(IdRestartPeratom, LAMMPS_NS::Modify, CharPtrPtr, id_restart_peratom);
MOVBED_EXPOSE(IndexRestartPeratom, LAMMPS_NS::Modify, IntPtr, index_restart_peratom);
MOVBED_EXPOSE(EndOfStepEvery, LAMMPS_NS::Modify, IntPtr, end_of_step_every);
using IntPtrPtr = int**;
MOVBED_EXPOSE(NSwap, LAMMPS_NS::Comm, int, nswap);
MOVBED_EXPOSE(SendProc, LAMMPS_NS::Comm, IntPtr, sendproc);
MOVBED_EXPOSE(RecvProc, LAMMPS_NS::Comm, IntPtr, recvproc);
MOVBED_EXPOSE(SendNum, LAMMPS_NS::Comm, IntPtr, sendnum);
MOVBED_EXPOSE(RecvNum, LAMMPS_NS::Comm, IntPtr, recvnum);
MOVBED_EXPOSE(FirstRecv, LAMMPS_NS::Comm, IntPtr, firstrecv);
MOVBED_EXPOSE(SendList, LAMMPS_NS::Comm, IntPtrPtr, sendlist);
MOVBED_EXPOSE(ExternalForceClear, LAMMPS_NS::Integrate, int, external_force_clear);
MOVBED_EXPOSE(TriggerSq, LAMMPS_NS::Neighbor, double, triggersq);
MOVBED_EXPOSE(XHold, LAMMPS_NS::Neighbor, DoublePtrPtr, xhold);
MOVBED_EXPOSE(BoxCheck, LAMMPS_NS::Neighbor, int, boxcheck);
MOVBED_EXPOSE(ListPostForce, LAMMPS_NS::Modify, IntPtr, list_post_force);
using LAMMPS_NS::FixWallGran;
using ModelPtr = LIGGGHTS::Walls::IGranularWall*;
using PropertyPtr = LAMMPS_NS::FixPropertyAtom*;
using ContactDataPtr = LAMMPS_NS::FixContactPropertyAtomWall*;
MOVBED_EXPOSE(WallComputeFlag, FixWallGran, int, computeflag_);
MOVBED_EXPOSE(WallShearUpdate, FixWallGran, int, shearupdate_);
MOVBED_EXPOSE(WallAddFlag, FixWallGran, int, addflag_);
MOVBED_EXPOSE(WallNLocal, FixWallGran, int, nlocal_);
MOVBED_EXPOSE(WallX, FixWallGran, DoublePtrPtr, x_);
MOVBED_EXPOSE(WallF, FixWallGran, DoublePtrPtr, f_);
MOVBED_EXPOSE(WallRadius, FixWallGran, DoublePtr, radius_);
MOVBED_EXPOSE(WallRMass, FixWallGran, DoublePtr, rmass_);
MOVBED_EXPOSE(WallCutNeighMax, FixWallGran, double, cutneighmax_);
MOVBED_EXPOSE(WallModel, FixWallGran, ModelPtr, impl);
MOVBED_EXPOSE(WallHistory, FixWallGran, PropertyPtr, fix_history_primitive_);
using PrimitivePtr = LAMMPS_NS::PrimitiveWall*;
MOVBED_EXPOSE(WallPrimitive, FixWallGran, PrimitivePtr, primitiveWall_);
MOVBED_EXPOSE(WallShear, FixWallGran, int, shear_);
MOVBED_EXPOSE(WallMulticontact, FixWallGran, ContactDataPtr, fix_store_multicontact_data_);
MOVBED_EXPOSE(WallR0, FixWallGran, double, r0_);
MOVBED_EXPOSE(WallRebuildList, FixWallGran, bool, rebuildPrimitiveNeighlist_);
using IntContainer = LAMMPS_NS::ScalarContainer<int>;
MOVBED_EXPOSE(PrimitiveNeighbours, LAMMPS_NS::PrimitiveWall, IntContainer, neighlist);
using LAMMPS_NS::FixGravity;
using MultispherePtr = LAMMPS_NS::FixMultisphere*;
MOVBED_EXPOSE(GravityVarFlag, FixGravity, int, varflag);
MOVBED_EXPOSE(GravityXAcc, FixGravity, double, xacc);
MOVBED_EXPOSE(GravityYAcc, FixGravity, double, yacc);
MOVBED_EXPOSE(GravityZAcc, FixGravity, double, zacc);
MOVBED_EXPOSE(GravityEFlag, FixGravity, int, eflag);
MOVBED_EXPOSE(GravityEnergy, FixGravity, double, egrav);
MOVBED_EXPOSE(GravityMultisphere, FixGravity, MultispherePtr, fm);
// fix_gravity.cpp's enum {CONSTANT, EQUAL} for varflag (not in its header)
constexpr int kGravityConstant = 0;
#undef MOVBED_EXPOSE

}  // namespace

TemplateView template_view(FixTemplateMultisphere& f) {
  return {f.*member_of(NSpheres{}), f.*member_of(XSphere{}),      f.*member_of(RSphere{}),
          f.*member_of(XBound{}),   f.*member_of(REquiv{}),       f.*member_of(MassSet{}),
          f.*member_of(Moi{}),      f.*member_of(Inertia{}),      f.*member_of(ExSpace{}),
          f.*member_of(EySpace{}),  f.*member_of(EzSpace{}),      f.*member_of(Displace{}),
          f.*member_of(XcmToXb{}),  f.*member_of(VolumeExpect{}), f.*member_of(MassExpect{})};
}

int restart_peratom_index(LAMMPS_NS::Modify& modify, const char* id) {
  char** ids = modify.*member_of(IdRestartPeratom{});
  int* index = modify.*member_of(IndexRestartPeratom{});
  for (int k = 0; k < modify.nfix_restart_peratom; ++k)
    if (ids != nullptr && std::strcmp(ids[k], id) == 0) return index[k];
  return -1;
}

bool end_of_step_fires(LAMMPS_NS::Modify& modify, long long step) {
  const int* every = modify.*member_of(EndOfStepEvery{});
  for (int k = 0; k < modify.n_end_of_step; ++k)
    if (every[k] > 0 && step % every[k] == 0) return true;
  return false;
}

GhostSwaps ghost_swaps(LAMMPS_NS::Comm& comm) {
  return {comm.*member_of(NSwap{}),   comm.*member_of(SendProc{}), comm.*member_of(RecvProc{}),
          comm.*member_of(SendNum{}), comm.*member_of(RecvNum{}),  comm.*member_of(FirstRecv{}),
          comm.*member_of(SendList{})};
}

int& external_force_clear(LAMMPS_NS::Integrate& integrate) {
  return integrate.*member_of(ExternalForceClear{});
}

SkinCheckView skin_check_view(LAMMPS_NS::Neighbor& neighbor) {
  return {neighbor.*member_of(TriggerSq{}), neighbor.*member_of(XHold{}),
          neighbor.*member_of(BoxCheck{}) != 0};
}

int*& post_force_list(LAMMPS_NS::Modify& modify) {
  return modify.*member_of(ListPostForce{});
}

WallGranView wall_gran_view(FixWallGran& w) {
  return {w.*member_of(WallComputeFlag{}), w.*member_of(WallShearUpdate{}),
          w.*member_of(WallAddFlag{}),     w.*member_of(WallNLocal{}),
          w.*member_of(WallX{}),           w.*member_of(WallF{}),
          w.*member_of(WallRadius{}),      w.*member_of(WallRMass{}),
          w.*member_of(WallCutNeighMax{}), w.*member_of(WallModel{}),
          w.*member_of(WallHistory{}),     w.*member_of(WallPrimitive{}),
          w.*member_of(WallShear{}) != 0,  w.*member_of(WallMulticontact{}) != nullptr,
          w.store_sum_normal_force(),      w.*member_of(WallR0{}),
          w.*member_of(WallRebuildList{})};
}

LAMMPS_NS::ScalarContainer<int>& primitive_neighbours(LAMMPS_NS::PrimitiveWall& wall) {
  return wall.*member_of(PrimitiveNeighbours{});
}

GravityView gravity_view(FixGravity& g) {
  return {g.*member_of(GravityVarFlag{}) == kGravityConstant,
          g.*member_of(GravityXAcc{}),
          g.*member_of(GravityYAcc{}),
          g.*member_of(GravityZAcc{}),
          g.*member_of(GravityEFlag{}),
          g.*member_of(GravityEnergy{}),
          g.*member_of(GravityMultisphere{})};
}

}  // namespace movbed::styles
