format: jb-book
root: book/intro
parts:
  - caption: The problem
    chapters:
      - file: book/system-model
      - file: notebooks/system-model
  - caption: The method, step by step
    chapters:
      - file: notebooks/toy-methods
      - file: notebooks/roadmap
      - file: notebooks/slack-variables
      - file: notebooks/taylor-bounds
      - file: notebooks/dinkelbach
      - file: notebooks/algorithm1
      - file: notebooks/beyond-algorithm1
  - caption: Reproduction
    chapters:
      - file: notebooks/figure1
      - file: notebooks/figures2-3
      - file: notebooks/figure4
      - file: notebooks/table1
      - file: notebooks/figure5
      - file: notebooks/local-optima
  - caption: Beyond the paper
    chapters:
      - file: notebooks/robust
      - file: notebooks/los-nlos
      - file: notebooks/rotary-wing
  - caption: Going further
    chapters:
      - file: notebooks/explorer
      - file: book/classroom
      - file: notebooks/performance
      - file: book/errata
      - file: notebooks/modelling-choices
  - caption: Reference
    chapters:
      - file: book/notation
      - file: book/glossary
      - file: book/references
      - file: book/api
      - file: book/contributing
