# The 2-agent demo team (deploy/scenarios/*.yaml have two agents) on its onboard network
# 10.42.0.0/24: `coflow launch --team deploy/teams/demo.yaml --scenario ... --out runs/x`.
# Edit the addresses, users and keys to your computers (docs/deployment.md).
name: demo
domain: 0
# Every ssh and scp gets these: the computers' host keys must be known (ssh-keyscan once).
ssh_options:
  - StrictHostKeyChecking=yes
max_clock_offset_ms: 5      # warned about above this (chrony keeps a LAN within ~0.1 ms)
computers:
  # A ground computer runs the simulator for a hardware-in-the-loop rehearsal; for a
  # real flight replace `sim` with `mocap_bridge` on the motion-capture network (and add
  # a mocap section to the scenario) and fly --clock wall.
  - name: ground
    ssh: {host: 10.42.0.10, user: coflow, key: ~/.ssh/coflow_team}
    install: /usr/local                 # coflow and its processes in /usr/local/bin
    work: /var/tmp/coflow               # copied files and the runs' folders
    address: 10.42.0.10                 # its DDS address on the onboard network
    profile: {file: ../profiles/team.xml, name: coflow_team}
    processes: [sim]
  - name: leader                        # the leader's onboard computer (an Intel NUC in the paper)
    ssh: {host: 10.42.0.1, user: coflow, key: ~/.ssh/coflow_team}
    address: 10.42.0.1
    profile: {file: ../profiles/team.xml, name: coflow_team}
    processes: [planner]
  - name: uav1
    ssh: {host: 10.42.0.11, user: coflow, key: ~/.ssh/coflow_team}
    address: 10.42.0.11
    profile: {file: ../profiles/team.xml, name: coflow_team}
    processes: [agent 1]
  - name: uav2
    ssh: {alias: uav2}                  # or an alias of ~/.ssh/config (user, port, key there)
    address: 10.42.0.12
    profile: {file: ../profiles/team.xml, name: coflow_team}
    processes: [agent 2]
