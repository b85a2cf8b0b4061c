#pragma once
/// The generated IDL sample types (build artefacts of idl/*.idl: module aquafel_idl, and ROS 2's
/// sensor_msgs::msg::NavSatFix). These headers are light (no Fast DDS entities); the type
/// supports (*PubSubTypes.h) stay inside the adapter.
#include "aquafel_idl/all.h"
