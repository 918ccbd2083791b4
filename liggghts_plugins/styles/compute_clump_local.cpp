// compute clump/local: per-clump rows from the multisphere body table (see the header).
#include "compute_clump_local.h"

#include <algorithm>
#include <cstring>

#include "error.h"
#include "fix_multisphere.h"
#include "memory.h"
#include "modify.h"
#include "multisphere.h"
#include "update.h"

namespace movbed::styles {
namespace {

using Field = ComputeClumpLocal::Field;

struct FieldInfo {
  Field field;
  const char* keyword;
  int width;
};

// The keyword table: one row per body property a user can ask for.
constexpr FieldInfo kFields[] = {
    {Field::id, "id", 1},       {Field::type, "type", 1},     {Field::nspheres, "nspheres", 1},
    {Field::mass, "mass", 1},   {Field::xcm, "xcm", 3},       {Field::vcm, "vcm", 3},
    {Field::omega, "omega", 3}, {Field::angmom, "angmom", 3}, {Field::quat, "quat", 4},
    {Field::fcm, "fcm", 3},     {Field::torque, "torque", 3},
};

const FieldInfo* find_field(const char* keyword) {
  for (const FieldInfo& info : kFields)
    if (std::strcmp(info.keyword, keyword) == 0) return &info;
  return nullptr;
}

const FieldInfo& info_of(Field field) {
  for (const FieldInfo& info : kFields)
    if (info.field == field) return info;
  return kFields[0];
}

std::string allowed_keywords() {
  std::string list;
  for (const FieldInfo& info : kFields) list += std::string(list.empty() ? "" : " ") + info.keyword;
  return list + " fix";
}

template <class Container>
Container& body_property(LAMMPS_NS::Multisphere& data, const char* name, LAMMPS_NS::Error& error) {
  auto* container = data.prop().getElementProperty<Container>(name);
  if (container == nullptr) {
    const std::string msg = std::string("compute clump/local: body property '") + name +
                            "' not found in the multisphere body table";
    error.all(FLERR, msg.c_str());
  }
  return *container;
}

}  // namespace

ComputeClumpLocal::ComputeClumpLocal(LAMMPS_NS::LAMMPS* instance, int& iarg, int narg, char** arg)
    : Compute(instance, iarg, narg, arg) {
  array_local = nullptr;  // NOTE: LIGGGHTS' Compute does not initialise the local outputs
  vector_local = nullptr;
  if (igroup != 0)
    error->all(FLERR,
               "Illegal compute clump/local command: group must be 'all' (every clump of the "
               "multisphere fix is listed; clumps have no group membership)");
  parse_arguments(iarg, narg, arg);
  for (Field field : fields_) ncols_ += info_of(field).width;
  local_flag = 1;
  size_local_rows = 0;
  size_local_cols = ncols_ == 1 ? 0 : ncols_;  // LIGGGHTS: 0 means a local vector
}

ComputeClumpLocal::~ComputeClumpLocal() {
  memory->destroy(values_);
  delete[] array_local;
}

void ComputeClumpLocal::parse_arguments(int iarg, int narg, char** arg) {
  for (; iarg < narg; ++iarg) {
    if (std::strcmp(arg[iarg], "fix") == 0) {
      if (iarg + 1 >= narg)
        error->all(FLERR, "Illegal compute clump/local command: keyword 'fix' needs a fix ID");
      if (!fix_id_.empty())
        error->all(FLERR, "Illegal compute clump/local command: keyword 'fix' given twice");
      fix_id_ = arg[++iarg];
      continue;
    }
    const FieldInfo* info = find_field(arg[iarg]);
    if (info == nullptr) {
      const std::string msg =
          std::string("Illegal compute clump/local command: unknown keyword '") + arg[iarg] +
          "' (allowed: " + allowed_keywords() + ")";
      error->all(FLERR, msg.c_str());
    }
    if (std::find(fields_.begin(), fields_.end(), info->field) != fields_.end())
      error->all(FLERR, (std::string("Illegal compute clump/local command: field '") + arg[iarg] +
                         "' given twice")
                            .c_str());
    fields_.push_back(info->field);
  }
  if (fields_.empty())
    fields_ = {Field::id,  Field::type,  Field::mass, Field::xcm,
               Field::vcm, Field::omega, Field::quat};
}

void ComputeClumpLocal::init() {
  LAMMPS_NS::Fix* fix = nullptr;
  if (fix_id_.empty()) {
    fix = modify->find_fix_style("multisphere", 0);
    if (fix == nullptr)
      error->all(FLERR,
                 "compute clump/local needs a fix multisphere or multisphere/pgs defined before "
                 "the run");
  } else {
    fix = modify->find_fix_id(fix_id_.c_str());
    if (fix == nullptr || std::strncmp(fix->style, "multisphere", 11) != 0) {
      const std::string msg = "compute clump/local: keyword 'fix': '" + fix_id_ +
                              "' is not the ID of a fix multisphere or multisphere/pgs";
      error->all(FLERR, msg.c_str());
    }
  }
  fix_ = static_cast<LAMMPS_NS::FixMultisphere*>(fix);
}

std::vector<std::string> ComputeClumpLocal::column_names() const {
  std::vector<std::string> names;
  for (Field field : fields_) {
    const FieldInfo& info = info_of(field);
    if (info.width == 1) {
      names.emplace_back(info.keyword);
      continue;
    }
    for (int k = 1; k <= info.width; ++k)
      names.push_back(std::string(info.keyword) + "[" + std::to_string(k) + "]");
  }
  return names;
}

void ComputeClumpLocal::grow_rows(int nrows) {
  if (nrows <= nmax_) return;
  nmax_ = nrows + nrows / 2 + 1;
  memory->destroy(values_);
  memory->create(values_, nmax_ * ncols_, "clump/local:values");
  delete[] array_local;
  array_local = new double*[nmax_];
  for (int i = 0; i < nmax_; ++i) array_local[i] = values_ + static_cast<long>(i) * ncols_;
  vector_local = values_;
}

void ComputeClumpLocal::fill_row(int ibody, double* row) {
  LAMMPS_NS::Multisphere& data = fix_->data();
  for (Field field : fields_) {
    switch (field) {
      case Field::id:
        *row++ = data.tag(ibody);
        break;
      case Field::type:
        *row++ = body_property<LAMMPS_NS::ScalarContainer<int>>(data, "clumptype", *error)(ibody);
        break;
      case Field::nspheres:
        *row++ = data.nrigid(ibody);
        break;
      case Field::mass:
        *row++ = data.mass(ibody);
        break;
      case Field::xcm:
        data.xcm(row, ibody);
        row += 3;
        break;
      case Field::vcm:
        data.vcm(row, ibody);
        row += 3;
        break;
      case Field::omega:
        data.omega(row, ibody);
        row += 3;
        break;
      case Field::angmom:
        data.angmom(row, ibody);
        row += 3;
        break;
      case Field::quat:
        data.quat(row, ibody);
        row += 4;
        break;
      case Field::fcm:
      case Field::torque: {
        const char* name = field == Field::fcm ? "fcm" : "torque";
        const double* v =
            body_property<LAMMPS_NS::VectorContainer<double, 3>>(data, name, *error)(ibody);
        for (int k = 0; k < 3; ++k) *row++ = v[k];
        break;
      }
    }
  }
}

void ComputeClumpLocal::compute_local() {
  invoked_local = update->ntimestep;
  const int nbody = fix_->n_body();
  grow_rows(nbody);
  for (int ibody = 0; ibody < nbody; ++ibody) fill_row(ibody, array_local[ibody]);
  size_local_rows = nbody;
}

double ComputeClumpLocal::memory_usage() {
  return static_cast<double>(nmax_) * (ncols_ * sizeof(double) + sizeof(double*));
}

}  // namespace movbed::styles
