# Zero to JupyterHub (the jupyterhub Helm chart) for a lecture of hundreds: the explorer in each
# student's own server, one pod per student.
#
#   docker build -f deploy/z2jh/Dockerfile -t <registry>/ueejam-explorer:<tag> . && docker push ...
#   helm upgrade --install ueejam jupyterhub/jupyterhub --namespace ueejam --create-namespace \
#     --values deploy/z2jh/config.yaml --set singleuser.image.name=<registry>/ueejam-explorer \
#     --set singleuser.image.tag=<tag>
#
# The limits per student are ueejam.classroom.hub.student_limits of the hub's recorded run
# (benchmarks/results/hub-bench.json); tests/test_deploy.py checks that they still are.
hub:
  config:
    JupyterHub:
      # each student signs up with a name and a password of their own (the chart's hub image has it)
      authenticator_class: native
    NativeAuthenticator:
      open_signup: true
      minimum_password_length: 8
    Authenticator:
      allow_all: true
    KubeSpawner:
      # Voila's extension as the class server sets Voila (ueejam.classroom.hub.singleuser_args)
      args:
        - --VoilaConfiguration.template=ueejam
        - --VoilaConfiguration.show_tracebacks=False
        - '--VoilaConfiguration.extension_denylist=["jupyterlab-jupytext", "ipylab"]'
        - --VoilaExecutor.iopub_timeout=300
        - --VoilaExecutor.raise_on_iopub_timeout=True
        - --ServerApp.kernel_manager_class=ueejam.classroom.hub_kernels.HubKernelManager
        - --ServerApp.jpserver_extensions=ueejam.classroom.hub_kernels=True
        - --ClassKernelManager.spare_kernels=0
        - --ClassKernelManager.disconnect_grace=10
        - --MappingKernelManager.cull_idle_timeout=120
        - --MappingKernelManager.cull_interval=5
        - --MappingKernelManager.cull_connected=False
  # a lecture arriving at once: spawns the hub starts at a time
  concurrentSpawnLimit: 64

singleuser:
  image:
    name: ueejam-explorer
    tag: latest
    pullPolicy: IfNotPresent
  defaultUrl: /voila/render/explorer-app.ipynb
  cmd: jupyterhub-singleuser
  extraEnv:
    # the class template (no request to another host), where pip installed it in the image
    JUPYTER_PATH: /usr/local/lib/python3.11/site-packages/ueejam/classroom/data/jupyter
    # the student's own class directory, seeded from the image's pre-warmed one at start, and their
    # own queue: one solve at a time, their CPU limit
    UEEJAM_CLASSROOM_DIR: /home/jovyan/.ueejam/class
    UEEJAM_CACHE_DIR: /home/jovyan/.ueejam/class
    UEEJAM_SOLVE_SLOTS: "1"
    # the student's last solved settings, for a reload (ueejam.classroom.settings)
    UEEJAM_EXPLORER_SETTINGS: /home/jovyan/.ueejam/explorer-settings.json
  lifecycleHooks:
    postStart:
      exec:
        command:
          - python
          - -m
          - ueejam.classroom.hub
          - --start-student
          - /home/jovyan
          - --from
          - /opt/ueejam/class
  memory:
    guarantee: 432M
    limit: 960M
  cpu:
    guarantee: 0.05
    limit: 1
  storage:
    type: dynamic
    capacity: 1Gi

# a closed tab's server is stopped after 20 minutes without activity
cull:
  enabled: true
  timeout: 1200
  every: 300

scheduling:
  # pack students' pods onto as few nodes as fit their guarantees, so an autoscaler can free the rest
  userScheduler:
    enabled: true
  podPriority:
    enabled: true
  # a few pods' room kept free, so the first students of a lecture do not wait for a new node
  userPlaceholder:
    enabled: true
    replicas: 8

# the students' image on every node before the lecture, not pulled at the first student's spawn
prePuller:
  hook:
    enabled: true
  continuous:
    enabled: true
