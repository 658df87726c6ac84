// An initiator socket to bind a peripheral's target socket to in model tests that have no
// bus: SystemC requires every socket to be bound by the end of elaboration, and on the board
// the bus binds them.
#pragma once

#include <tlm_utils/simple_initiator_socket.h>
#include <systemc>

namespace dm642::testing {

struct SocketBinder : sc_core::sc_module {
    tlm_utils::simple_initiator_socket<SocketBinder> out{"out"};
    explicit SocketBinder(sc_core::sc_module_name name) : sc_core::sc_module(name) {}
};

}  // namespace dm642::testing
