#pragma once
/// The generated IDL sample types (build artefacts of idl/*.idl, module aquafel_idl). These
/// headers are light (no Fast DDS entities); the type supports (*PubSubTypes.h) stay inside the
/// adapter.
#include "aquafel_idl/guidance.h"
#include "aquafel_idl/mission.h"
#include "aquafel_idl/model.h"
#include "aquafel_idl/session.h"
#include "aquafel_idl/status.h"
#include "aquafel_idl/vehicle.h"
#include "aquafel_idl/zones.h"
