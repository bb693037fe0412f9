#pragma once
/// Vehicles collide with each other through the contact model (docs/models/contact.md,
/// "Vehicle-vehicle contact"): a scheduler tick hook, serial with no module running, so
/// the result does not depend on the number of workers.
///
/// On every tick at which some vehicle's plant has stepped since the last pass (its rate
/// group ran), a uniform hash grid over the vehicles' bounding spheres (cell = the largest
/// sphere's diameter; each vehicle checks the 27 cells around its own) finds the candidate
/// pairs, in vehicle order; contact::resolve_vehicle_contact detects and resolves each,
/// and the plants continue from the new state (MulticopterPlant::apply_contact_response).
/// A pair that starts touching is an event in both plants: "collision uav3 / uav7:
/// 2.4 m/s" (the normal approach speed).
///
/// Only plants (multicopter_plant) with contact on take part.

#include "canyon/runtime/resources.hpp"
#include "canyon/runtime/scheduler.hpp"
#include "canyon/sim/vehicles.hpp"

namespace canyon::sim {

/// Adds the vehicle-vehicle contact pass to `scheduler` (after Scheduler::initialize) for
/// the vehicles of `vehicles`; does nothing with fewer than two plants with contact. The
/// pass is kept as resource `vehicle_contact` (a second call finds it and adds nothing).
/// Returns the number of vehicles taking part.
std::size_t add_vehicle_contact_hook(runtime::Scheduler& scheduler, const VehicleSet& vehicles,
                                     runtime::Resources& resources);

}  // namespace canyon::sim
