  # The dds.security block for a hil configuration whose folder holds the files of
  # tools/make-dds-security.sh in sec/ (docs/dds.md, "Who may fire a valve"); indented to go
  # under dds:. Each process takes its own identity: pinblast control the controller's,
  # pinblast valve-sim the valves', pinblast hil (which only listens) the monitor's.
  security:
    identity_ca: sec/ca.pem
    permissions_ca: sec/ca.pem
    governance: sec/governance.p7s
    controller:
      certificate: sec/controller.pem
      private_key: sec/controller.key
      permissions: sec/controller-permissions.p7s
    valves:
      certificate: sec/valves.pem
      private_key: sec/valves.key
      permissions: sec/valves-permissions.p7s
    monitor:
      certificate: sec/monitor.pem
      private_key: sec/monitor.key
      permissions: sec/monitor-permissions.p7s
