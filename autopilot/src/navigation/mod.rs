//! The high level: the mission and its tasks, turned into orders for the helm.
