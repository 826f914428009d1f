// Registers the TypeObject of every dynavoid and px4_msgs type with Fast DDS's
// type factory, so that discovery carries type information (a spy can then print
// samples without our headers). Call once before creating any writer; the
// runtime's Participant does. Safe to call more than once.
#pragma once

namespace dynavoid::msgs {
void register_all_types();
}
