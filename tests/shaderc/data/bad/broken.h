// The error is on line 3 of this header.
float broken_helper() {
  return not_declared_here;
}
