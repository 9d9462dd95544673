int packet_size(void) {
  return 404;
}
