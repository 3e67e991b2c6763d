# tests of coordinator/
