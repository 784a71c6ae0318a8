# Rehearsal on one machine: the demo team's three computers all at localhost, each with a
# folder of its own, over the machine's own sshd (`ssh localhost true` must work without
# a password: docs/deployment.md). Nothing leaves the machine (DDS on 127.0.0.1).
#   coflow launch --team deploy/teams/rehearsal_localhost.yaml \
#     --scenario deploy/scenarios/single_obstacle.yaml --out /tmp/rehearsal
name: rehearsal
domain: 0
computers:
  - name: leader
    ssh: {host: 127.0.0.1}
    install: /usr/local
    work: /tmp/coflow-rehearsal/leader
    address: 127.0.0.1
    profile: {file: ../profiles/team.xml, name: coflow_team}
    processes: [sim, planner]
  - name: uav1
    ssh: {host: 127.0.0.1}
    install: /usr/local
    work: /tmp/coflow-rehearsal/uav1
    address: 127.0.0.1
    profile: {file: ../profiles/team.xml, name: coflow_team}
    processes: [agent 1]
  - name: uav2
    ssh: {host: 127.0.0.1}
    install: /usr/local
    work: /tmp/coflow-rehearsal/uav2
    address: 127.0.0.1
    profile: {file: ../profiles/team.xml, name: coflow_team}
    processes: [agent 2]
