"""graspq_nodes: thin rclpy nodes over graspq_core (conversions in ``conversions``)."""
