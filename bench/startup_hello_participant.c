/* A reference for dpw-bench-startup: libddsc's cost of joining a DDS domain (argv[1], the
   configuration from $CYCLONEDDS_URI) with one participant, then leaving it. */
#include <stdlib.h>

#include <dds/dds.h>

int main(int argc, char** argv) {
  const dds_domainid_t domain = argc > 1 ? (dds_domainid_t)atoi(argv[1]) : DDS_DOMAIN_DEFAULT;
  const dds_entity_t p = dds_create_participant(domain, NULL, NULL);
  if (p < 0) return 1;
  return dds_delete(p) < 0 ? 1 : 0;
}
