format: jb-book
root: book/intro
parts:
  - caption: The derivations
    chapters:
      - file: derivations/01-model
      - file: derivations/02-gait
      - file: derivations/03-boundary-conditions
      - file: derivations/04-performance
      - file: derivations/05-pontryagin
      - file: derivations/06-existence
  - caption: Results
    chapters:
      - file: derivations/07-simulations
      - file: derivations/08-errata
      - file: derivations/09-export
      - file: derivations/10-optimality
      - file: derivations/11-beyond-two-pieces
      - file: book/explore
  - caption: Using wormsym
    chapters:
      - file: book/guide/evaluate
      - file: book/guide/crawlers
      - file: book/guide/optimize
      - file: book/guide/export
      - file: book/guide/sweeps-and-engines
      - file: book/using
      - file: book/guide/building
      - file: book/guide/reference
      - file: book/guide/glossary
  - caption: Reference
    chapters:
      - file: book/cite
      - file: book/api/index
        sections:
          - file: book/api/model
          - file: book/api/simulate
          - file: book/api/derive
          - file: book/api/numeric
          - file: book/api/export
          - file: book/api/design
          - file: book/api/paper
          - file: book/api/optimize
          - file: book/api/peers
          - file: book/api/verbs
          - file: book/api/display
          - file: book/api/app
