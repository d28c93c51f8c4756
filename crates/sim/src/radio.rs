//! The radio medium that carries the nodes' datagrams between robots.
